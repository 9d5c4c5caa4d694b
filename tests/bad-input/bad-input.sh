#!/bin/sh
# The bad-input catalogue: every case must give a clear one-line error naming the file,
# line or key, a nonzero exit, and leave no output file.
. "$(dirname "$0")/../tools/lib.sh"
D="$TOP/tests/bad-input/data"
FIX="$TOP/$BUILD/tests/abi"
OUT="$WORK/out.msh"

# case NAME EXIT MESSAGE CMD... : exit code, message, one line, no output left
case_() {
    name=$1
    rm -f "$OUT"
    expect_run "$@"
    n=$(wc -l <"$WORK/err")
    [ "$n" -eq 1 ] || bad "$name: $n lines on stderr, want 1" "$(cat "$WORK/err")"
    [ ! -e "$OUT" ] || bad "$name: left an output file"
    # nothing half-written next to it either
    ls "$WORK" | grep -q '^out\.msh' && bad "$name: left a temporary file" "$(ls "$WORK")"
    return 0
}

# a valid pipeline to start from
cat >"$WORK/good.json" <<'JSON'
{"dimension": 2, "stages": [{"plugin": "transform", "params": {"scale": 2}}]}
JSON
run() { "$NOFFSET" run "$@" -o "$OUT"; }
G="$D/square.poly"
pj() { printf '%s\n' "$2" >"$WORK/$1.json"; echo "$WORK/$1.json"; }

# --- pipeline JSON ---
case_ "malformed JSON names file:line:col" 2 "bad1.json:2:2: malformed JSON near '\"stages\": []}'" \
    run "$(pj bad1 '{"dimension": 2
 "stages": []}')" -i "$G"
case_ "truncated JSON" 2 "malformed JSON (unexpected end of file)" run "$(pj bad2 '{"dimension": 2, "stages": [')" -i "$G"
case_ "missing pipeline file" 2 "nosuch.json: cannot open" run "$WORK/nosuch.json" -i "$G"
case_ "unknown top-level key" 2 "stagse: unknown key; did you mean stages?" \
    run "$(pj k '{"dimension": 2, "stagse": []}')" -i "$G"
case_ "bad dimension" 2 "dimension: expected 2 or 3" run "$(pj d '{"dimension": 4, "stages": [{"plugin": "transform"}]}')" -i "$G"
case_ "empty stages" 2 "stages: expected a non-empty array" run "$(pj e '{"dimension": 2, "stages": []}')" -i "$G"
case_ "unknown plugin" 2 "stages[0].plugin: unknown plugin 'nosuch' (searched" \
    run "$(pj u '{"dimension": 2, "stages": [{"plugin": "nosuch"}]}')" -i "$G"
case_ "unknown parameter with suggestion" 2 "stages[0].params.scal: unknown parameter of transform; did you mean scale?" \
    run "$(pj p '{"dimension": 2, "stages": [{"plugin": "transform", "params": {"scal": 2}}]}')" -i "$G"
case_ "wrong parameter type" 2 "stages[0].params.scale: transform expects a number" \
    run "$(pj t '{"dimension": 2, "stages": [{"plugin": "transform", "params": {"scale": "2"}}]}')" -i "$G"
case_ "parameter out of range" 2 "stages[0].params.rotate: 400 is out of range [-360, 360] deg" \
    run "$(pj r '{"dimension": 2, "stages": [{"plugin": "transform", "params": {"rotate": 400}}]}')" -i "$G"
case_ "unknown stage key" 2 "stages[0].parmas: unknown key; did you mean params?" \
    run "$(pj s '{"dimension": 2, "stages": [{"plugin": "transform", "parmas": {}}]}')" -i "$G"
case_ "unknown sizing key" 2 "sizing.global.hlco: unknown sizing key; did you mean hloc?" \
    run "$(pj z '{"dimension": 2, "sizing": {"global": {"hlco": 1}}, "stages": [{"plugin": "transform"}]}')" -i "$G"
case_ "unknown region in sizing" 2 "sizing.regions[0].region: unknown region 'oxide'" \
    run "$(pj zr '{"dimension": 2, "sizing": {"regions": [{"region": "oxide", "maxedgelength": 1}]}, "stages": [{"plugin": "transform"}]}')" -i "$G"
case_ "--set with a bad key" 2 "--set stages[3].params.scale: no such place in the pipeline" \
    run "$WORK/good.json" -i "$G" --set "stages[3].params.scale=1"
case_ "--set value out of range" 2 "stages[0].params.scale: -1 is out of range" \
    run "$WORK/good.json" -i "$G" --set "stages[0].params.scale=-1"
case_ "unknown output extension" 2 "" "$NOFFSET" run "$WORK/good.json" -i "$G" -o "$WORK/out.xyz"
case_ "unknown --format" 2 "" run "$WORK/good.json" -i "$G" --format stl
case_ "dimension mismatch" 2 "a 2D geometry, but" \
    run "$(pj dm '{"dimension": 3, "stages": [{"plugin": "transform"}]}')" -i "$G"
case_ "no input geometry" 2 "no input geometry" run "$WORK/good.json"
case_ "unknown CLI option" 2 "unknown option or missing value: --frobnicate" run "$WORK/good.json" --frobnicate

# --- geometry ---
case_ "missing geometry file" 2 "nosuch.poly" run "$WORK/good.json" -i "$D/nosuch.poly"
case_ "wrong count in .poly names file and line" 2 "badcount.poly:" run "$WORK/good.json" -i "$D/badcount.poly"
case_ "NaN coordinate" 2 "nan.poly:5: coordinate x of vertex 3 is not finite" run "$WORK/good.json" -i "$D/nan.poly"
case_ "inf coordinate" 2 "inf.poly:5: coordinate y of vertex 3 is not finite" run "$WORK/good.json" -i "$D/inf.poly"
case_ "duplicate vertices" 2 "duplicates vertex" run "$WORK/good.json" -i "$D/duplicate.poly"
case_ "crossing segments" 2 "cross" run "$WORK/good.json" -i "$D/crossing.poly"
case_ "vertex on a segment" 2 "onsegment.poly:9: vertex 5 lies on the interior of segment 1" run "$WORK/good.json" -i "$D/onsegment.poly"
case_ "non-closed region (dangling segment)" 2 "dangling.poly" run "$WORK/good.json" -i "$D/dangling.poly"
case_ "region point outside" 2 "outside" run "$WORK/good.json" -i "$D/outside-seed.poly"
case_ "malformed sidecar" 2 "badsidecar.json" run "$WORK/good.json" -i "$D/badsidecar.poly"
case_ "marker missing from sidecar" 2 "marker 1 is not in" run "$WORK/good.json" -i "$D/unknownmarker.poly"
# a geometry the 3D flow cannot mesh exactly (sloped facets that are not extruded strips):
# the recovery must stop (in seconds, not at its Steiner budget) naming the facet
case_ "3D sloped facet that is no strip" 1 "boundary recovery does not converge" \
    run "$TOP/pipelines/3d-isotropic.json" -i "$D/pyramid.poly" -q
# a facet claiming 2^31 - 1 polygons (found by fuzzing: an int overflow before the fix)
printf '8 3 0 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n6 1\n2147483647 0 1\n4 1 2 3 4\n' \
    >"$WORK/bigfacet.poly"
case_ "3D facet with an absurd polygon count" 2 "bigfacet.poly:11: facet 1: bad polygon or hole count" \
    run "$TOP/pipelines/3d-isotropic.json" -i "$WORK/bigfacet.poly"

# --- plugins ---
pf() { printf '{"dimension": 2, "plugin_path": ["%s"], "stages": [{"plugin": "%s"}]}\n' "$FIX" "$1" >"$WORK/$1.json"; echo "$WORK/$1.json"; }
case_ "ABI-mismatched plugin" 2 "plugin built for noffset ABI 2.0, this host has ABI 1.0" run "$(pf future-abi)" -i "$G"
case_ "plugin without entry symbol" 2 "no entry symbol nof_plugin_entry" run "$(pf no-entry)" -i "$G"
case_ "failing stage leaves nothing" 1 "fixture failure" run "$(pf failing-stage)" -i "$G"

# --- check ---
expect_run "check of a missing mesh exits 2" 2 "nosuch.msh" "$NOFFSET" check "$WORK/nosuch.msh"
printf 'not a mesh\n' >"$WORK/garbage.msh"
expect_run "check of garbage exits 2" 2 "garbage.msh" "$NOFFSET" check "$WORK/garbage.msh"
finish
