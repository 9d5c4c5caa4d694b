#!/bin/sh
# Randomized end-to-end suite of the complete 2D flow (pipelines/2d-noffset.json) on
# generated device-like geometries (tests/e2e/2d-random-geometry.py: planar stacks,
# round-bottom trenches, LOCOS-like beaks, thin oxides on arcs, blocks with corners, with
# random hloc / factor / maxlevel / hglob / maxedgelength).  Every case must
#   - run (the pipeline's own exact check requires a BMCDT),
#   - pass the independent verifier (../shared/tools/verify/verify.py) with no
#     negative Box coupling,
#   - leave nothing unrefined in 2d-refine (edge lengths, angles) within its budget,
#   - have no angle above the sidecar's global maxangle away from input corners,
#   - have no angle in silicon above the pipeline's Silicon caps of 2d-refine
#     (material_maxangle, layer_maxangle) away from input corners.
# It prints the median first-layer anisotropy, the fraction of front edges kept and the
# obtuse triangles in silicon (exact count of the check; those whose obtuse angle is at an
# input corner separately, from 2d-refine's report).
#   NOF_E2E_2D_COUNT  number of geometries (default 500; 50 with NOF_TEST_QUICK)
#   NOF_E2E_2D_FIRST  first geometry number (default 0): a failing case is gen-<k>
#   NOF_E2E_2D_KEEP   keep the work folder (its path is printed)
#   NOF_E2E_2D_SNAPSHOT  copy bin/ and plugins/ to the work folder first, so that builds
#                     running at the same time cannot swap the binaries under the suite
set -u
BUILD=${BUILD:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
noffset="$top/$BUILD/bin/noffset"
verify=$(cd "$top/.." && pwd)/shared/tools/verify
if [ -n "${NOF_TEST_QUICK:-}" ]; then N=${NOF_E2E_2D_COUNT:-50}; else N=${NOF_E2E_2D_COUNT:-500}; fi
first=${NOF_E2E_2D_FIRST:-0}
if [ ! -x /usr/bin/python3 ] || [ ! -f "$verify/verify.py" ]; then
    echo "FAIL 2d-random: needs /usr/bin/python3 and $verify/verify.py"
    exit 1
fi
tmp=$(mktemp -d)
if [ -n "${NOF_E2E_2D_KEEP:-}" ]; then echo "work folder: $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
if [ -n "${NOF_E2E_2D_SNAPSHOT:-}" ]; then
    mkdir -p "$tmp/snap" && cp -r "$top/$BUILD/bin" "$top/$BUILD/plugins" "$tmp/snap/" || exit 1
    noffset="$tmp/snap/bin/noffset"
fi
. "$top/tests/e2e/random-cases.shlib"
random_cases 2d-random "$top/pipelines/2d-noffset.json" "$first" "$N" "$tmp"
/usr/bin/python3 - "$tmp" "$first" "$N" "$verify" "$top/pipelines/2d-noffset.json" <<'EOF' || fail=$((fail + 1))
import contextlib, io, json, os, statistics, sys
tmp, first, n, vdir, pipe = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
sys.path.insert(0, vdir)
import verify  # the independent verifier, run in this one process for all meshes
import meshio
import numpy as np


def silicon_cap(pipe):
    """The pipeline's largest Silicon cap of 2d-refine (material and layers), or None."""
    caps = []
    for st in json.load(open(pipe))["stages"]:
        if st["plugin"] != "2d-refine":
            continue
        for key in ("material_maxangle", "layer_maxangle"):
            spec = st.get("params", {}).get(key, "")
            vals = [float(v.split("=")[1]) for v in spec.replace(";", ",").split(",")
                    if v.split("=")[0].strip() == "Silicon"]
            if not vals:
                return None
            caps.append(min(vals))
    return max(caps) if caps else None


def largest_angle_off_corners(msh, poly, regions=None):
    """Largest triangle angle (degrees) over triangles without an input vertex (of the
    regions with these ids, when given)."""
    lines = [l.split() for l in open(poly) if l.strip() and not l.startswith("#")]
    nv = int(lines[0][0])
    corners = {(float(l[1]), float(l[2])) for l in lines[1:1 + nv]}
    m = meshio.read(msh)
    P = m.points[:, :2]
    T = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
    if regions is not None:
        R = np.concatenate([d for c, d in zip(m.cells, m.cell_data["gmsh:physical"])
                            if c.type == "triangle"])
        T = T[np.isin(R, list(regions))]
    at_corner = np.array([(x, y) in corners for x, y in P])
    T = T[~at_corner[T].any(axis=1)]
    a, b, c = P[T[:, 0]], P[T[:, 1]], P[T[:, 2]]
    worst = 0.0
    for p, q, r in ((a, b, c), (b, c, a), (c, a, b)):
        u, w = q - p, r - p
        cos = (u * w).sum(1) / np.sqrt((u * u).sum(1) * (w * w).sum(1))
        worst = max(worst, float(np.degrees(np.arccos(np.clip(cos, -1, 1))).max(initial=0)))
    return worst


bad, aniso, kept, points, angles = 0, [], [], [], []
si_cap = silicon_cap(pipe)
si_obtuse, si_triangles, si_at_corners, si_zero, si_cases = 0, 0, 0, 0, 0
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
    r = fig.get("2d-refine", {})
    left = {key: r.get(key, 0) for key in ("unrefined_long_triangles", "unrefined_obtuse_triangles",
                                           "stopped_by_budget", "unsplittable_edges")}
    if any(left.values()):
        print(f"FAIL gen-{k}: 2d-refine left {left}")
        bad += 1
    side = json.load(open(f"{tmp}/gen-{k}.json"))
    limit = side.get("suggested", {}).get("global", {}).get("maxangle", 150)
    worst = largest_angle_off_corners(msh, f"{tmp}/gen-{k}.poly")
    angles.append(worst)
    if worst > limit + 1e-6:
        print(f"FAIL gen-{k}: largest angle {worst:.2f} > maxangle {limit} away from input corners")
        bad += 1
    rj = json.load(open(rep))
    si = [r for r in rj["check"]["box"]["regions"] if r.get("material") == "Silicon"]
    if si:
        si_cases += 1
        o = sum(r["obtuse"] for r in si)
        si_obtuse += o
        si_triangles += sum(r["elements"] for r in si)
        si_zero += o == 0
        si_at_corners += sum(fig.get("2d-refine", {}).get(f"obtuse_at_input_corners.{r['name']}", 0)
                             for r in si)
        if si_cap is not None:
            worst_si = largest_angle_off_corners(msh, f"{tmp}/gen-{k}.poly", {r["region"] for r in si})
            if worst_si > si_cap + 1e-6:
                print(f"FAIL gen-{k}: largest angle in silicon {worst_si:.2f} > its cap {si_cap} "
                      f"away from input corners")
                bad += 1
    b = fig.get("2d-bmcdt", {})
    if b.get("front_edges"):
        kept.append(b["front_edges_kept_fraction"])
    points.append(json.load(open(rep))["mesh"].get("points", 0))
    # first-layer anisotropy: the shared tool's median |e|/h per layered interface side
    side = f"{tmp}/gen-{k}.json"
    out = io.StringIO()
    sys.argv = ["aniso2d.py", msh, side, "--min", "0"]
    with contextlib.redirect_stdout(out):
        import runpy
        try:
            runpy.run_path(f"{vdir}/aniso2d.py", run_name="__main__")
        except SystemExit:
            pass
    for row in out.getvalue().split("\n"):
        parts = row.split()
        if len(parts) == 4 and int(parts[3]) > 0:
            aniso.append(float(parts[2]))
med = lambda v: statistics.median(v) if v else float("nan")
print(f"verified {n} meshes: {bad} failed; median points {med(points):.0f}; first-layer |e|/h "
      f"median {med(aniso):.3g} (p10 {sorted(aniso)[len(aniso) // 10] if aniso else float('nan'):.3g}); "
      f"front edges kept: median {med(kept):.3f}, min {min(kept) if kept else float('nan'):.3f}; "
      f"largest angle off input corners: max {max(angles) if angles else float('nan'):.1f}; "
      f"obtuse in silicon: {si_obtuse} of {si_triangles} triangles ({si_at_corners} at input "
      f"corners), none in {si_zero} of {si_cases} meshes")
sys.exit(1 if bad else 0)
EOF
if [ "$fail" -ne 0 ]; then
    echo "FAIL 2d-random ($fail)"
    exit 1
fi
echo "ok 2d-random"
