#!/bin/sh
# The CLI: help, version, plugins, describe, run with -o / --format / --set / --report, check.
. "$(dirname "$0")/../tools/lib.sh"
G="$TOP/pipelines/geometry/nmos.poly"
expect_run "--help" 0 "" "$NOFFSET" --help
grep -q "noffset run PIPELINE" "$WORK/out" || grep -q "run PIPELINE.json" "$WORK/out" && ok "--help lists run" || bad "--help" "$(cat "$WORK/out")"
expect_run "--version" 0 "" "$NOFFSET" --version
grep -q "^noffset $(cat "$TOP/VERSION") (plugin ABI 1.0)" "$WORK/out" && ok "--version text" || bad "--version" "$(cat "$WORK/out")"
expect_run "no command" 2 "usage" "$NOFFSET"
expect_run "unknown command" 2 "unknown command 'frob'" "$NOFFSET" frob
expect_run "plugins" 0 "" "$NOFFSET" plugins
awk '{print $1}' "$WORK/out" | grep -qx transform && ok "plugins: name first" || bad "plugins" "$(cat "$WORK/out")"
expect_run "describe transform" 0 "" "$NOFFSET" describe transform
grep -q "rotate .*deg" "$WORK/out" && ok "describe shows unit" || bad "describe" "$(cat "$WORK/out")"
expect_run "describe --markdown" 0 "" "$NOFFSET" describe transform --markdown
grep -q '^| `scale` | real | `1` |' "$WORK/out" && ok "markdown table row" || bad "markdown" "$(cat "$WORK/out")"
cat >"$WORK/p.json" <<'JSON'
{"dimension": 2, "stages": [{"plugin": "transform", "params": {"scale": 2}}],
 "outputs": [{"path": "{name}-scaled.node"}]}
JSON
cd "$WORK" || exit 1
expect_run "run writes the pipeline's outputs with {name}" 0 "" "$NOFFSET" run "$WORK/p.json" -i "$G" -q
[ -f "$WORK/nmos-scaled.node" ] && ok "nmos-scaled.node written" || bad "output missing" "$(ls "$WORK")"
[ ! -s "$WORK/err" ] && ok "-q prints nothing" || bad "-q printed" "$(cat "$WORK/err")"
expect_run "--set overrides a parameter" 0 "" "$NOFFSET" run "$WORK/p.json" -i "$G" -q --set "stages[0].params.scale=3" -o "$WORK/s3.node"
# nmos is 3 um wide: scaled by 3 the largest x is 9
awk 'NR>1 && $1 !~ /^#/ && NF>=3 {if ($2 > m) m = $2} END {exit !(m == 9)}' "$WORK/s3.node" && ok "scale 3 applied" || bad "--set not applied" "$(head -n 5 "$WORK/s3.node")"
expect_run "-o none writes nothing, --report writes JSON" 0 "" "$NOFFSET" run "$WORK/p.json" -i "$G" -o none --report "$WORK/r.json"
$PY -c "import json,sys; r=json.load(open('$WORK/r.json')); assert r['stages'][0]['plugin']=='transform'; assert r['stages'][0]['wall_s']>=0; assert r['peak_rss_bytes']>0; assert r['outputs']==[]" 2>"$WORK/py.log" && ok "report content" || bad "report" "$(cat "$WORK/py.log")"
grep -q "stages\[0\] transform" "$WORK/err" && ok "per-stage summary on stderr" || bad "no stage summary" "$(cat "$WORK/err")"
expect_run "--format overrides the extension" 0 "" "$NOFFSET" run "$WORK/p.json" -i "$G" -q -o "$WORK/x.out" --format vtu
grep -q "<VTKFile" "$WORK/x.out" && ok "--format vtu wrote VTK to x.out" || bad "--format" "$(ls "$WORK")"
# determinism: same input and parameters -> byte-identical output
"$NOFFSET" run "$WORK/p.json" -i "$G" -q -o "$WORK/a.node" && "$NOFFSET" run "$WORK/p.json" -i "$G" -q -o "$WORK/b.node"
cmp -s "$WORK/a.node" "$WORK/b.node" && ok "byte-identical output" || bad "output differs between runs"
# progress on stderr only when it is a terminal (script(1) gives the run a pty)
if command -v script >/dev/null 2>&1; then
    script -qc "$NOFFSET run $TOP/pipelines/2d-noffset.json -i $TOP/pipelines/geometry/nmos.poly -o none" /dev/null 2>&1 |
        tr '\r' '\n' | grep -q "2d-noffset: .*%" && ok "progress shown on a terminal" || bad "no progress on a terminal"
    "$NOFFSET" run "$TOP/pipelines/2d-noffset.json" -i "$TOP/pipelines/geometry/nmos.poly" -o none 2>"$WORK/e" >/dev/null
    grep -q "%" "$WORK/e" && bad "progress printed to a non-terminal" || ok "no progress when stderr is a file"
fi
finish
