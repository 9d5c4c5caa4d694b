#!/bin/sh
# End to end: pipelines/3d-isotropic-slivers.json (3d-isotropic with sliver suppression)
# on cube-corner and ecl-bipolar.  The run's own check (require bmcdt, allow
# sliver-deviations) must pass; `noffset check --allow sliver-deviations` must pass and
# list only sliver deviations; the strict check must fail exactly on them (when there are
# any); verify.py must find no equatorial or feature-edge violation and exactly as many
# non-Delaunay tetrahedra as the check lists; the stage must have fewer slivers after.
. "$(dirname "$0")/../tools/lib.sh"
GEO="$SHARED/geometry"
VERIFY="$SHARED/tools/verify/verify.py"
PIPE="$TOP/pipelines/3d-isotropic-slivers.json"
jget() { $PY -c "import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2].split('.'):
    d=d[int(k)] if k.isdigit() else d[k]
print(d)" "$1" "$2"; }
for g in cube-corner ecl-bipolar; do
    geo="$GEO/$g.poly"
    out="$WORK/$g.msh"
    if ! timeout 300 "$NOFFSET" run "$PIPE" -i "$geo" -o "$out" -q --report "$WORK/r.json" \
        >"$WORK/log" 2>&1; then
        bad "$g: run failed" "$(tail -n 3 "$WORK/log")"
        continue
    fi
    ok "$g: ran, its check (require bmcdt, allow sliver-deviations) passed"
    before=$(jget "$WORK/r.json" stages.3.figures.slivers_before)
    after=$(jget "$WORK/r.json" stages.3.figures.slivers_after)
    dev=$(jget "$WORK/r.json" stages.3.figures.deviation_tetrahedra)
    if $PY -c "import sys; sys.exit(not float(sys.argv[2]) < float(sys.argv[1]))" "$before" "$after"; then
        ok "$g: slivers $before -> $after ($dev tetrahedra with a deviation)"
    else
        bad "$g: slivers $before -> $after"
    fi
    "$NOFFSET" check "$out" --geometry "$geo" --allow sliver-deviations --json >"$WORK/c.json" 2>&1
    crc=$?
    sl=$(jget "$WORK/c.json" delaunay.sliver_deviations.elements)
    viol=$(jget "$WORK/c.json" delaunay.violating_elements)
    if [ $crc -eq 0 ] && [ "$sl" = "$viol" ] && $PY -c "import sys; sys.exit(int(float(sys.argv[1])) != int(float(sys.argv[2])))" "$sl" "$dev"; then
        ok "$g: noffset check --allow sliver-deviations: $sl sliver deviations, no real violation"
    else
        bad "$g: noffset check --allow sliver-deviations (exit $crc, $viol violating, $sl sliver deviations, stage: $dev)"
    fi
    "$NOFFSET" check "$out" --geometry "$geo" >/dev/null 2>&1
    src=$?
    if { [ "$viol" = 0 ] && [ $src -eq 0 ]; } || { [ "$viol" != 0 ] && [ $src -eq 1 ]; }; then
        ok "$g: the strict check (no --allow) exits $src"
    else
        bad "$g: the strict check exits $src with $viol violating elements"
    fi
    "$PY" "$VERIFY" "$out" --summary-line >"$WORK/v" 2>&1
    line=$(tail -n 1 "$WORK/v")
    nd=$(printf '%s\n' "$line" | sed -n 's/.*nondelaunay=\([0-9]*\).*/\1/p')
    case "$line" in
    *" equatorial=0 edge_diametral=0 "*)
        if [ "$nd" = "$(printf '%.0f' "$sl")" ]; then
            ok "$g: verify.py: spheres empty, $nd non-Delaunay tetrahedra as listed"
        else
            bad "$g: verify.py counts $nd non-Delaunay tetrahedra, noffset check $sl" "$line"
        fi ;;
    *) bad "$g: verify.py" "$(tail -n 3 "$WORK/v")" ;;
    esac
done
# unseen geometries: the first cases of the randomized 3D suite (one of each kind); the
# run's own check (allow sliver-deviations) must pass and the stage and the check must
# count the same deviations
"$PY" "$TOP/tests/e2e/3d-random-geometry.py" "$WORK/rnd" 0 6 >/dev/null 2>&1 ||
    bad "3d-random-geometry.py failed"
for k in 0 1 2 3 4 5; do
    geo="$WORK/rnd/gen-$k.poly"
    [ -f "$geo" ] || continue
    if timeout 60 "$NOFFSET" run "$PIPE" -i "$geo" -o none -q --report "$WORK/r.json" \
        >"$WORK/log" 2>&1; then
        dev=$(jget "$WORK/r.json" stages.3.figures.deviation_tetrahedra)
        sl=$(jget "$WORK/r.json" check.delaunay.sliver_deviations.elements)
        if [ "$(printf '%.0f' "$dev")" = "$(printf '%.0f' "$sl")" ]; then
            ok "gen-$k: check passed, $sl sliver deviations"
        else
            bad "gen-$k: the stage counts $dev deviations, the check $sl"
        fi
    else
        bad "gen-$k: run failed" "$(tail -n 3 "$WORK/log")"
    fi
done
finish
