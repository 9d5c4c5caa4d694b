#!/bin/sh
# The quadtree fill of the shipped 2D pipeline (pipelines/2d-noffset.json, 2d-quadtree):
# on every public 2D geometry the stage must fill the silicon void (leaves > 0), and the
# obtuse triangles in silicon outside the layers (2d-refine's obtuse.REGION minus
# obtuse_in_layers.REGION over the Silicon regions) must stay below the bound measured
# with the fill (docs/plugins-2d-quadtree.md; the counts before the fill are in the
# comments: the bounds are about 15 % above the counts with it).
. "$(dirname "$0")/../tools/lib.sh"
GEO="$SHARED/geometry"
PIPE="$TOP/pipelines/2d-noffset.json"
[ -d "$GEO" ] || { echo "no shared geometries at $GEO"; exit 1; }
# geometry:bound  (measured with the fill; before it: nmos 107, corner-tests 214,
# thin-oxide 530, locos 182, trench-igbt 124)
for case in nmos:49 corner-tests:246 thin-oxide:370 locos:97 trench-igbt:67; do
    g=${case%%:*}
    bound=${case#*:}
    if ! "$NOFFSET" run "$PIPE" -i "$GEO/$g.poly" -o none -q --report "$WORK/r.json" >"$WORK/log" 2>&1; then
        bad "$g: run failed" "$(tail -n 3 "$WORK/log")"
        continue
    fi
    got=$("$PY" - "$WORK/r.json" "$GEO/$g.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
side = json.load(open(sys.argv[2]))
silicon = {v["name"] for v in side["regions"].values() if v.get("material") == "Silicon"}
fig = {}
leaves = -1
for s in r["stages"]:
    if s["plugin"] == "2d-refine":
        fig = s["figures"]
    if s["plugin"] == "2d-quadtree":
        leaves = int(s["figures"].get("leaves", 0))
iso = sum(fig.get("obtuse." + n, 0) - fig.get("obtuse_in_layers." + n, 0) for n in silicon)
print(int(leaves), int(iso))
EOF
)
    set -- $got
    if [ "${1:-0}" -gt 0 ]; then ok "$g: quadtree fill, $1 leaves"; else bad "$g: no quadtree leaves ($got)"; fi
    if [ "${2:-99999}" -le "$bound" ]; then
        ok "$g: $2 obtuse triangles in silicon outside the layers (bound $bound)"
    else
        bad "$g: $2 obtuse triangles in silicon outside the layers, above the bound $bound"
    fi
done
finish
