#!/bin/sh
# Benchmark of the isotropic 3D flow (pipelines/3d-isotropic.json, issue 8): every public
# 3D geometry with its suggested sizes, and ecl-bipolar refined to about 10^5 tetrahedra
# (hglob = maxedgelength = 0.3 um everywhere).  Per case: per-stage wall time, the exact
# check's time, points, tetrahedra, peak memory and bytes per tetrahedron.  A case that
# does not finish within LIMIT seconds is reported as such.  Benchmarks measure; they never
# fail on a figure.
#   BUILD=build sh tests/bench/3d-isotropic.sh [LIMIT]
BUILD=${BUILD:-build}
LIMIT=${1:-120}
top=$(cd "$(dirname "$0")/../.." && pwd)
noffset=$top/$BUILD/bin/noffset
geo=${NOF_GEOMETRY_DIR:-$(cd "$top/.." && pwd)/shared/geometry}
[ -x "$noffset" ] || { echo "3d-isotropic: $noffset is not built"; exit 1; }
[ -x /usr/bin/time ] || { echo "3d-isotropic: /usr/bin/time is missing (apt-get install time)"; exit 1; }
dir=$top/$BUILD/bench/3d-isotropic
mkdir -p "$dir"

run_case() { # label geometry [--set ...]
    label=$1 g=$2
    shift 2
    if ! timeout "$LIMIT" /usr/bin/time -f "%M" -o "$dir/time.txt" "$noffset" run \
        "$top/pipelines/3d-isotropic.json" -i "$g" -o none --report "$dir/report.json" -q \
        "$@" >"$dir/run.log" 2>&1; then
        printf '%-22s did not finish in %s s or failed: %s\n' "$label" "$LIMIT" \
            "$(tail -n 1 "$dir/run.log" | cut -c1-80)"
        return 0
    fi
    /usr/bin/python3 - "$label" "$dir/report.json" "$(tail -n 1 "$dir/time.txt")" <<'EOF'
import json, sys
label, rep, kb = sys.argv[1], json.load(open(sys.argv[2])), int(sys.argv[3])
stages = " ".join(f"{s['plugin']} {s['wall_s']:.2f}" for s in rep["stages"])
chk = rep.get("check", {}).get("wall_s", 0.0)
n, ne = rep["mesh"]["points"], rep["mesh"]["elements"]
print(f"{label:22s} {rep['total_s']:7.2f} s  {stages}  check {chk:.2f}  "
      f"{n} points {ne} tets  {kb / 1024:.1f} MB  {kb * 1024 / max(ne, 1):.0f} B/tet")
EOF
}

echo "case                   total      stages (s)                                      check  size  peak"
for g in "$geo"/*.poly; do
    name=$(basename "$g" .poly)
    /usr/bin/python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['dimension'] == 3 else 1)" \
        "${g%.poly}.json" || continue
    run_case "$name" "$g"
done
run_case "ecl-bipolar h=0.3" "$geo/ecl-bipolar.poly" \
    --set sizing.global.hglob=0.3 --set sizing.global.maxedgelength=0.3
