#!/bin/sh
# A/B benchmark of the two 2D flows: pipelines/2d-noffset.json (A: normal offsetting with
# the global intersection test, then triangulation of the voids) against
# pipelines/2d-reconnect.json (B: the layers grown inside the boundary grid's CDT with
# local reconnection, thesis 3.5) on every public 2D geometry, median of RUNS runs (each
# its own process, through `noffset bench --json`).
#   layer growth  2d-noffset + 2d-triangulation or 2d-quadtree (A; the quadtree also
#                 fills the isotropic silicon) vs 2d-reconnect (B), median ms
#   bmcdt, refine the later stages, median ms; total = all stages
#   layers        deepest layer; fronts = front edges 2d-bmcdt received (locked by B,
#                 of them recovered by swapping), kept = fraction 2d-bmcdt did not split
#   +bmcdt        points added by Delaunisation (2d-bmcdt), on front edges in brackets
#   +refine       points added by 2d-refine
#   layered mesh  quality of the mesh as 2d-bmcdt leaves it (before the refinement hides
#                 the differences): largest angle, obtuse triangles, p90 / max of the
#                 aspect ratio l / rho (`noffset check --json`, run once: output is
#                 deterministic)
#   final         largest angle, obtuse triangles, median first-layer anisotropy |e|/h on
#                 the growing sides of the layered interfaces (the shared tool
#                 ../shared/tools/verify/aniso2d.py, median of its per-side medians), and
#                 the BMCDT verdict of the final mesh
#   RUNS     runs per pipeline and geometry (default 5)
#   BENCH_GEOMETRY  one .poly instead of all public 2D geometries
BUILD=${BUILD:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
noffset="$top/$BUILD/bin/noffset"
geodir=$(cd "$top/.." && pwd)/shared/geometry
aniso=$(cd "$top/.." && pwd)/shared/tools/verify/aniso2d.py
runs=${RUNS:-5}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
A="$top/pipelines/2d-noffset.json"
B="$top/pipelines/2d-reconnect.json"
# the two flows cut after 2d-bmcdt: the layered mesh itself
for p in A B; do
    eval src=\$$p
    /usr/bin/python3 - "$src" "$tmp/$p-layered.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
cut = [s["plugin"] for s in d["stages"]].index("2d-bmcdt") + 1
d["stages"], d["outputs"] = d["stages"][:cut], []
d["pipeline"] += "-layered"
json.dump(d, open(sys.argv[2], "w"))
PYEOF
done
if [ -n "${BENCH_GEOMETRY:-}" ]; then geos=$BENCH_GEOMETRY; else geos=$(ls "$geodir"/*.poly); fi
for geo in $geos; do
    side="${geo%.poly}.json"
    [ "$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['dimension'])" "$side")" = 2 ] || continue
    g=$(basename "$geo" .poly)
    "$noffset" bench "$A" "$B" -i "$geo" -n "$runs" --json >"$tmp/$g.bench.json" 2>"$tmp/$g.err" ||
        { echo "bench failed on $g: $(tail -n 1 "$tmp/$g.err")"; continue; }
    for p in A B; do
        eval pipe=\$$p
        "$noffset" run "$tmp/$p-layered.json" -i "$geo" -o "$tmp/$g.$p.layered.msh" -q >/dev/null 2>&1 &&
            "$noffset" check "$tmp/$g.$p.layered.msh" --json >"$tmp/$g.$p.layered.check.json" 2>/dev/null
        "$noffset" run "$pipe" -i "$geo" -o "$tmp/$g.$p.msh" -q >/dev/null 2>&1 &&
            "$noffset" check "$tmp/$g.$p.msh" --json >"$tmp/$g.$p.check.json" 2>/dev/null &&
            /usr/bin/python3 "$aniso" "$tmp/$g.$p.msh" "$side" --min 0 >"$tmp/$g.$p.aniso" 2>/dev/null
    done
    echo "$g" >>"$tmp/list"
done
[ -f "$tmp/list" ] || { echo "no 2D geometry benchmarked"; exit 1; }
/usr/bin/python3 - "$tmp" "$runs" <<'PYEOF'
import json, os, statistics, sys
tmp, runs = sys.argv[1], sys.argv[2]
names = open(f"{tmp}/list").read().split()

def med(rows, key, i):
    v = rows.get(key, [None, None])[i]
    return v.get("median") if isinstance(v, dict) else None

def check(g, p, layered):
    f = f"{tmp}/{g}.{p}.{'layered.' if layered else ''}check.json"
    return json.load(open(f)) if os.path.exists(f) and os.path.getsize(f) else {}

def fmt(x, spec="{:.0f}"):
    return "-" if x is None else spec.format(x)

cols = ["geometry", "flow", "growth ms", "bmcdt ms", "refine ms", "total ms", "MB", "points",
        "elements", "layers", "fronts (swapped)", "kept", "+bmcdt (fronts)", "+refine",
        "layered: maxang obtuse aspect p90/max", "final: maxang obtuse aniso", "BMCDT"]
table = []
for g in names:
    rows = json.load(open(f"{tmp}/{g}.bench.json"))["geometries"]
    rows = next(iter(rows.values()))
    for i, flow in enumerate(("A noffset", "B reconnect")):
        if i == 0:
            # the voids are triangulated by 2d-triangulation, or by 2d-quadtree (which
            # also fills the isotropic silicon) in the shipped pipeline
            voids = [med(rows, f"time {p} [ms]", 0) for p in ("2d-triangulation", "2d-quadtree")]
            grow = [med(rows, "time 2d-noffset [ms]", 0), sum(v for v in voids if v is not None)
                    if any(v is not None for v in voids) else None]
            growth = None if None in grow else sum(grow)
            layers = med(rows, "2d-noffset: max_layer", 0)
            swapped = ""
        else:
            growth = med(rows, "time 2d-reconnect [ms]", 1)
            layers = med(rows, "2d-reconnect: max_layer", 1)
            swapped = f" ({fmt(med(rows, '2d-reconnect: front_edges_recovered', 1))})"
        lay, fin = check(g, "AB"[i], True), check(g, "AB"[i], False)
        lq, fq = lay.get("quality", {}), fin.get("quality", {})
        asp = lq.get("aspect_ratio", {})
        af = f"{tmp}/{g}.{'AB'[i]}.aniso"
        an = [float(r.split()[2]) for r in (open(af).read().split("\n") if os.path.exists(af) else [])
              if len(r.split()) == 4 and int(r.split()[3]) > 0]
        kept = med(rows, "2d-bmcdt: front_edges_kept_fraction", i)
        mem = med(rows, "peak memory [MB]", i)
        verdict = med(rows, "check.verdict.bmcdt", i)
        table.append([
            g if i == 0 else "", flow, fmt(growth, "{:.1f}"),
            fmt(med(rows, "time 2d-bmcdt [ms]", i), "{:.1f}"),
            fmt(med(rows, "time 2d-refine [ms]", i), "{:.1f}"),
            fmt(med(rows, "time total, stages [ms]", i), "{:.1f}"),
            fmt(mem, "{:.1f}"),
            fmt(med(rows, "mesh points", i)), fmt(med(rows, "mesh elements", i)), fmt(layers),
            fmt(med(rows, "2d-bmcdt: front_edges", i)) + swapped,
            fmt(kept, "{:.3f}"),
            f"{fmt(med(rows, '2d-bmcdt: points_added', i))} ({fmt(med(rows, '2d-bmcdt: points_on_fronts', i))})",
            fmt(med(rows, "2d-refine: points_added", i)),
            f"{fmt(lq.get('max_angle'), '{:.1f}')} {fmt(lq.get('obtuse_elements'))} "
            f"{fmt(asp.get('p90'), '{:.1f}')}/{fmt(asp.get('max'), '{:.0f}')}",
            f"{fmt(fq.get('max_angle'), '{:.1f}')} {fmt(fq.get('obtuse_elements'))} "
            f"{fmt(statistics.median(an) if an else None, '{:.2f}')}",
            "PASS" if verdict == 1 else "FAIL"])
w = [max(len(str(r[c])) for r in table + [cols]) for c in range(len(cols))]
print(f"2d-noffset.json (A) vs 2d-reconnect.json (B), median of {runs} runs")
for r in [cols] + table:
    print("  ".join(str(x).ljust(w[c]) if c < 2 else str(x).rjust(w[c]) for c, x in enumerate(r)))
PYEOF
