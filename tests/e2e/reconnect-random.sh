#!/bin/sh
# Randomized end-to-end suite of the 2D-Reconnect flow (pipelines/2d-reconnect.json) on
# the generated device-like geometries of tests/e2e/2d-random-geometry.py (the generator
# of the 2d-noffset suite: planar stacks, round-bottom trenches, LOCOS-like beaks, thin
# oxides on arcs where fronts collide, blocks with right-angle corners; random hloc,
# factor, maxlevel, hglob, maxedgelength).  Every case must
#   - run (the pipeline's own exact check requires a BMCDT),
#   - pass the independent verifier (../shared/tools/verify/verify.py) with no
#     negative Box coupling,
#   - hand every front edge 2d-reconnect locked to 2d-bmcdt as a front edge,
#   - have grown at least one layer where the geometry has a growing boundary,
#   - leave nothing unrefined in 2d-refine (edge lengths, angles) within its budget.
# It prints the medians of the reconnect figures (points rejected, edges recovered by
# swapping, edges lost, front edges kept by 2d-bmcdt).
#   NOF_E2E_RECONNECT_COUNT  number of geometries (default 500, about 1.5 minutes on 2
#                            cores; 50 with NOF_TEST_QUICK)
#   NOF_E2E_RECONNECT_FIRST  first geometry number (default 1000, so the cases differ from
#                            those of 2d-random.sh): a failing case is gen-<k>
#   NOF_E2E_RECONNECT_KEEP   keep the work folder (its path is printed)
set -u
BUILD=${BUILD:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
noffset="$top/$BUILD/bin/noffset"
verify=$(cd "$top/.." && pwd)/shared/tools/verify
if [ -n "${NOF_TEST_QUICK:-}" ]; then N=${NOF_E2E_RECONNECT_COUNT:-50}; else N=${NOF_E2E_RECONNECT_COUNT:-500}; fi
first=${NOF_E2E_RECONNECT_FIRST:-1000}
if [ ! -x /usr/bin/python3 ] || [ ! -f "$verify/verify.py" ]; then
    echo "FAIL reconnect-random: needs /usr/bin/python3 and $verify/verify.py"
    exit 1
fi
tmp=$(mktemp -d)
if [ -n "${NOF_E2E_RECONNECT_KEEP:-}" ]; then echo "work folder: $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
. "$top/tests/e2e/random-cases.shlib"
random_cases reconnect-random "$top/pipelines/2d-reconnect.json" "$first" "$N" "$tmp"
/usr/bin/python3 - "$tmp" "$first" "$N" "$verify" <<'PYEOF' || fail=$((fail + 1))
import contextlib, io, json, os, statistics, sys
tmp, first, n, vdir = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
sys.path.insert(0, vdir)
import verify  # the independent verifier, in this one process for all meshes
bad = 0
figs = {key: [] for key in ("points_rejected", "front_edges_recovered", "front_edges_lost",
                            "max_layer", "kept")}
for k in range(first, first + n):
    msh, rep = f"{tmp}/gen-{k}.msh", f"{tmp}/gen-{k}.report.json"
    if not os.path.exists(msh):
        continue  # already reported by the pipeline run
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rc = verify.main([msh, "--summary-line"])
    line = out.getvalue().strip()
    if rc != 0 or "negbox=0" not in line:
        print(f"FAIL gen-{k}: verify.py: {line}")
        bad += 1
    fig = {s["plugin"]: s.get("figures", {}) for s in json.load(open(rep))["stages"]}
    r, b, f = fig.get("2d-reconnect", {}), fig.get("2d-bmcdt", {}), fig.get("2d-refine", {})
    if r.get("front_edges_locked") != b.get("front_edges"):
        print(f"FAIL gen-{k}: 2d-reconnect locked {r.get('front_edges_locked')} front edges, "
              f"2d-bmcdt got {b.get('front_edges')}")
        bad += 1
    if r.get("front_edges_geometry", 0) > 0 and r.get("max_layer", 0) < 1:
        print(f"FAIL gen-{k}: {r.get('front_edges_geometry')} growing boundary edges, no layer")
        bad += 1
    left = {key: f.get(key, 0) for key in ("unrefined_long_triangles", "unrefined_obtuse_triangles",
                                           "stopped_by_budget", "unsplittable_edges")}
    if any(left.values()):
        print(f"FAIL gen-{k}: 2d-refine left {left}")
        bad += 1
    for key in ("points_rejected", "front_edges_recovered", "front_edges_lost", "max_layer"):
        figs[key].append(r.get(key, 0))
    if b.get("front_edges"):
        figs["kept"].append(b["front_edges_kept_fraction"])
med = lambda v: statistics.median(v) if v else float("nan")
print(f"verified {n} meshes: {bad} failed; medians: layers {med(figs['max_layer']):.0f}, "
      f"points rejected {med(figs['points_rejected']):.0f}, edges recovered by swapping "
      f"{med(figs['front_edges_recovered']):.0f} (total {sum(figs['front_edges_recovered'])}), "
      f"lost {med(figs['front_edges_lost']):.0f} (total {sum(figs['front_edges_lost'])}); "
      f"front edges kept by 2d-bmcdt: median {med(figs['kept']):.3f}, "
      f"min {min(figs['kept']) if figs['kept'] else float('nan'):.3f}")
sys.exit(1 if bad else 0)
PYEOF
if [ "$fail" -ne 0 ]; then
    echo "FAIL reconnect-random ($fail)"
    exit 1
fi
echo "ok reconnect-random"
