#!/bin/sh
# The plugin SDK: stage an install, build a plugin out of tree with nothing but the
# installed headers and pkg-config, and run it in a pipeline with the installed binary.
. "$(dirname "$0")/../tools/lib.sh"
STAGE="$WORK/stage"
PREFIX=/opt/noffset-sdk-test
if make -s -C "$TOP" install BUILD="$BUILD" DESTDIR="$STAGE" PREFIX="$PREFIX" >"$WORK/install.log" 2>&1; then
    ok "make install DESTDIR=... PREFIX=..."
else
    bad "make install" "$(tail -n 20 "$WORK/install.log")"
    finish
    exit 1
fi
for f in bin/noffset include/noffset/noffset.h lib/pkgconfig/noffset.pc lib/noffset/plugins/transform.so; do
    [ -e "$STAGE$PREFIX/$f" ] && ok "installed $f" || bad "missing $f"
done
export PKG_CONFIG_PATH="$STAGE$PREFIX/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$STAGE"
mkdir -p "$WORK/myplugins"
cd "$WORK" || exit 1
cp "$TOP/tests/sdk/centroid-report.c" .
# shellcheck disable=SC2046
if cc -shared -fPIC $(pkg-config --cflags noffset) centroid-report.c -o myplugins/centroid-report.so 2>"$WORK/cc.log"; then
    ok "out-of-tree plugin builds with pkg-config --cflags noffset"
else
    bad "out-of-tree build" "$(cat "$WORK/cc.log")"
fi
cat >"$WORK/p.json" <<JSON
{"dimension": 2, "plugin_path": ["myplugins"],
 "stages": [{"plugin": "transform", "params": {"translate_x": 10}},
            {"plugin": "centroid-report", "params": {"center": true}},
            {"plugin": "centroid-report"}]}
JSON
BIN="$STAGE$PREFIX/bin/noffset"
expect_run "installed binary runs the third-party plugin" 0 "" \
    "$BIN" run "$WORK/p.json" -i "$TOP/pipelines/geometry/nmos.poly" -o none --report "$WORK/r.json"
$PY - "$WORK/r.json" <<'PYEOF' >"$WORK/py.log" 2>&1 && ok "report: centroid moved to the origin" || bad "report figures" "$(cat "$WORK/py.log")"
import json, sys
r = json.load(open(sys.argv[1]))
s = r["stages"]
assert s[1]["plugin"] == "centroid-report", s
cx = s[1]["figures"]["centroid_x"]
assert cx > 10, cx   # nmos spans x in [0, 3]; translated by 10
assert abs(s[2]["figures"]["centroid_x"]) < 1e-9 and abs(s[2]["figures"]["centroid_y"]) < 1e-9, s[2]
PYEOF
expect_run "installed binary lists installed plugins" 0 "" "$BIN" plugins
grep -q '^transform ' "$WORK/out" && ok "installed plugin directory found from the binary" || bad "plugins" "$(cat "$WORK/out")"
expect_run "describe the third-party plugin" 0 "" "$BIN" describe "$WORK/myplugins/centroid-report.so"
grep -q 'center' "$WORK/out" && ok "describe shows its parameter" || bad "describe" "$(cat "$WORK/out")"
finish
