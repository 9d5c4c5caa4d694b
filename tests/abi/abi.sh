#!/bin/sh
# ABI fixtures: plugins of another ABI, without entry symbol, with a mismatched name, and a
# failing stage are refused or reported with one-line messages naming file and versions.
. "$(dirname "$0")/../tools/lib.sh"
FIX="$TOP/$BUILD/tests/abi"
GEOM="$TOP/pipelines/geometry/nmos.poly"
pipe() { # plugin -> pipeline file
    cat >"$WORK/$1.json" <<JSON
{"dimension": 2, "plugin_path": ["$FIX"], "stages": [{"plugin": "$1"}]}
JSON
    echo "$WORK/$1.json"
}
expect_run "future major ABI refused" 2 "plugin built for noffset ABI 2.0, this host has ABI 1.0" \
    "$NOFFSET" run "$(pipe future-abi)" -i "$GEOM" -o "$WORK/o.msh"
one_line_error "future ABI"
expect_run "newer minor ABI refused" 2 "plugin built for noffset ABI 1.1, this host has ABI 1.0" \
    "$NOFFSET" run "$(pipe newer-minor)" -i "$GEOM" -o "$WORK/o.msh"
expect_run "no entry symbol refused by name" 2 "no-entry.so: not a noffset plugin (no entry symbol nof_plugin_entry)" \
    "$NOFFSET" run "$(pipe no-entry)" -i "$GEOM" -o "$WORK/o.msh"
expect_run "descriptor name must match the file" 2 "file is named 'wrong-name' but declares plugin 'other-name'" \
    "$NOFFSET" run "$(pipe wrong-name)" -i "$GEOM" -o "$WORK/o.msh"
expect_run "failing stage reports the plugin's message" 1 "stages[0] failing-stage: fixture failure after adding point" \
    "$NOFFSET" run "$(pipe failing-stage)" -i "$GEOM" -o "$WORK/o.msh"
one_line_error "failing stage"
[ ! -e "$WORK/o.msh" ] && ok "no output after failures" || bad "an output file was left"
expect_run "plugins lists and skips bad fixtures" 0 "skipped future-abi" \
    "$NOFFSET" plugins --plugin-path "$FIX"
grep -q '^transform ' "$WORK/out" && ok "plugins: transform listed first column" || bad "plugins output" "$(cat "$WORK/out")"
grep -q '^failing-stage ' "$WORK/out" && ok "plugins: fixture listed" || bad "plugins: fixture missing"
expect_run "describe unknown plugin" 2 "unknown plugin 'nosuch' (searched" "$NOFFSET" describe nosuch
expect_run "describe by path" 0 "" "$NOFFSET" describe "$FIX/failing-stage.so"
finish
