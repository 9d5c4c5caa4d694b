#!/bin/sh
# Randomized end-to-end suite of the isotropic 3D flow (pipelines/3d-isotropic.json, whatever
# stages it has) on generated device-like PLCs (tests/e2e/3d-random-geometry.py: stacked
# layers, boxes inside and on top of boxes, trenches with vertical and sloped walls, steps,
# extruded non-convex polygons and faceted arcs, several regions with interfaces, contacts
# on part of a face; overall scale 1e-3 .. 1e3 um).  Every case must
#   - be a valid geometry (the shared geomcheck3d.py with tetgen, when tetgen is installed),
#   - run within NOF_E2E_3D_TIMEOUT seconds (a hang is a failure),
#   - pass `noffset check OUT --geometry G.poly --require bmcdt`,
#   - have each region's volume equal to the geometry's (relative 1e-9),
# and every 7th case (7 is prime to the 6 kinds, so all kinds are sampled) must pass the
# independent verifier ../shared/tools/verify/verify.py (slow: a subset only).
#   NOF_E2E_3D_COUNT    number of geometries (default 200; 40 with NOF_TEST_QUICK)
#   NOF_E2E_3D_FIRST    first geometry number (default 0): a failing case is gen-<k>
#   NOF_E2E_3D_JOBS     cases run at the same time (default 2)
#   NOF_E2E_3D_TIMEOUT  seconds per case (default 30; the cases take 0.2 .. 4 s)
#   NOF_E2E_3D_KEEP     keep the work folder (its path is printed)
#   NOF_E2E_3D_SNAPSHOT copy bin/ and plugins/ to the work folder first, so that builds
#                       running at the same time cannot swap the binaries under the suite
set -u
BUILD=${BUILD:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
noffset="$top/$BUILD/bin/noffset"
shared=$(cd "$top/.." && pwd)/shared
if [ -n "${NOF_TEST_QUICK:-}" ]; then N=${NOF_E2E_3D_COUNT:-40}; else N=${NOF_E2E_3D_COUNT:-200}; fi
first=${NOF_E2E_3D_FIRST:-0}
if [ ! -x /usr/bin/python3 ] || [ ! -f "$shared/tools/verify/verify.py" ] ||
    [ ! -f "$shared/tools/geometry/plc3d.py" ]; then
    echo "FAIL 3d-random: needs /usr/bin/python3, $shared/tools/verify and $shared/tools/geometry"
    exit 1
fi
# Known failures (issue 8), by case number; each still runs, with a budget of 2 s (a
# passing case takes at most 0.5 s of CPU), and is reported as XFAIL, or as XPASS once it
# passes (then remove it here).  Last survey: 03:55 UTC 2026-12-14, none of 200 (and none
# of cases 200..499); 15 at 01:30, all at acute wedges of sloped facets or small angles.
xfail_hang=""
tmp=$(mktemp -d)
if [ -n "${NOF_E2E_3D_KEEP:-}" ]; then echo "work folder: $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
if [ -n "${NOF_E2E_3D_SNAPSHOT:-}" ]; then
    mkdir -p "$tmp/snap" && cp -r "$top/$BUILD/bin" "$top/$BUILD/plugins" "$tmp/snap/" || exit 1
    noffset="$tmp/snap/bin/noffset"
fi
t0=$(date +%s)
rc_generator="$top/tests/e2e/3d-random-geometry.py"
rc_jobs=${NOF_E2E_3D_JOBS:-2}
rc_generator_args="--jobs $rc_jobs"
if command -v tetgen >/dev/null 2>&1; then
    rc_generator_args="$rc_generator_args --check"
else
    echo "note: no tetgen, the geometries are not cross-checked with geomcheck3d.py"
fi
rc_timeout=${NOF_E2E_3D_TIMEOUT:-30}
rc_check=bmcdt
rc_xfail=$(printf '%s' "$xfail_hang" | tr '\n' ' ')
rc_xfail_timeout=2
. "$top/tests/e2e/random-cases.shlib"
random_cases 3d-random "$top/pipelines/3d-isotropic.json" "$first" "$N" "$tmp"
failed_runs=$fail
/usr/bin/python3 - "$tmp" "$first" "$N" <<'EOF' || fail=$((fail + 1))
import json, os, statistics, sys
tmp, first, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
bad, points, tets = 0, [], []
for k in range(first, first + n):
    b = f"{tmp}/gen-{k}"
    if not os.path.exists(b + ".msh"):
        continue  # reported by the run
    want = json.load(open(b + ".volumes.json"))[f"gen-{k}"]["volumes"]
    rep = json.load(open(b + ".report.json"))
    got = {r.get("name"): r.get("measure") for r in rep.get("check", {}).get("box", {}).get("regions", [])}
    for name, v in want.items():
        if got.get(name) is None or abs(got[name] - v) > 1e-9 * v:
            print(f"FAIL gen-{k}: region {name}: volume {got.get(name)} in the mesh, {v} in the geometry")
            bad += 1
    if set(got) - set(want):
        print(f"FAIL gen-{k}: regions {sorted(set(got) - set(want))} are not in the geometry")
        bad += 1
    points.append(rep["check"]["sizes"]["points"])
    tets.append(rep["check"]["sizes"]["elements"])
if points:
    print(f"region volumes of {len(points)} meshes: {bad} wrong; points median {statistics.median(points):.0f}, "
          f"max {max(points)}; tetrahedra median {statistics.median(tets):.0f}, max {max(tets)}")
sys.exit(1 if bad else 0)
EOF
# the independent verifier on every 7th mesh that was made
subset=""
k=$first
while [ "$k" -lt $((first + N)) ]; do
    [ $((k % 7)) -eq 0 ] && [ -f "$tmp/gen-$k.msh" ] && subset="$subset $tmp/gen-$k.msh"
    k=$((k + 1))
done
if [ -n "$subset" ]; then
    t1=$(date +%s)
    # shellcheck disable=SC2086  # the mesh paths are words
    NOF_SHARED_DIR=$shared /usr/bin/python3 "$top/tests/tools/verify_many.py" $subset >"$tmp/verify.txt" 2>&1
    grep '^[12] ' "$tmp/verify.txt" | sed "s|$tmp/||; s/^/FAIL verify.py: /"
    nv=$(grep -c '^0 ' "$tmp/verify.txt")
    nall=$(echo "$subset" | wc -w)
    echo "verify.py: $nv of $nall meshes pass ($(($(date +%s) - t1)) s)"
    [ "$nv" -eq "$nall" ] || fail=$((fail + 1))
fi
echo "3d-random: $N cases in $(($(date +%s) - t0)) s: $((N - failed_runs - xfail - xpass)) ran and passed the check," \
    "$failed_runs failed, $xfail known failures failed, $xpass known failures passed; $fail failures in all"
if [ "$fail" -ne 0 ]; then
    echo "FAIL 3d-random ($fail)"
    exit 1
fi
echo "ok 3d-random"
