#!/bin/sh
# Benchmark: 3D Delaunay of N random points in the unit cube read from a .node file
# (default N = 10^6), whole-process wall time and peak memory, against Debian's
# `tetgen -NEF` on the same file.  Target (issue 8): at most 2/3 of TetGen's time and
# under 150 bytes per tetrahedron at peak.
#   BUILD=build sh tests/bench/delaunay3d.sh [N]
BUILD=${BUILD:-build}
N=${1:-1000000}
bench=$BUILD/bench/bench_delaunay3d
[ -x "$bench" ] || { echo "delaunay3d: $bench is not built (make bench)"; exit 1; }
[ -x /usr/bin/time ] || { echo "delaunay3d: /usr/bin/time is missing (apt-get install time)"; exit 1; }
dir=$BUILD/bench/delaunay3d
mkdir -p "$dir"
node=$dir/random$N.node
[ -f "$node" ] || "$bench" --generate "$N" "$node" || exit 1

measure() { # label command... -> "wall_s peak_kb cpu_s" (cpu = user + sys: fairer on a
            # machine shared with other jobs)
    label=$1
    shift
    /usr/bin/time -f "%e %M %U %S" -o "$dir/time.txt" "$@" >"$dir/$label.out" 2>&1 || {
        echo "delaunay3d: $label failed:"; tail -n 5 "$dir/$label.out"; return 1; }
    awk '{ printf "%s %s %.2f\n", $1, $2, $3 + $4 }' "$dir/time.txt"
}

ours=$(measure noffset "$bench" "$node") || exit 1
set -- $ours
our_s=$1 our_kb=$2 our_cpu=$3
tets=$(sed -n 's/.*tets \([0-9]*\).*/\1/p' "$dir/noffset.out")
noffset=$BUILD/bin/noffset
if [ -x "$noffset" ] && [ -f pipelines/3d-delaunay.json ] &&
   "$noffset" run pipelines/3d-delaunay.json -i "$node" -o none >"$dir/pipeline.out" 2>&1; then
    pipe=$(measure pipeline "$noffset" run pipelines/3d-delaunay.json -i "$node" -o none)
else
    pipe="n/a"
fi
if command -v tetgen >/dev/null 2>&1; then
    cp "$node" "$dir/peer.node"
    peer=$(measure tetgen tetgen -NEFQ "$dir/peer.node") || exit 1
    set -- $peer
    tg_s=$1 tg_kb=$2 tg_cpu=$3
else
    tg_s=n/a tg_kb=n/a tg_cpu=n/a
fi
awk -v n="$N" -v t="$tets" -v s="$our_s" -v kb="$our_kb" -v c="$our_cpu" -v ts="$tg_s" \
    -v tkb="$tg_kb" -v tc="$tg_cpu" -v pipe="$pipe" 'BEGIN {
    printf "delaunay3d: %d points, %d tetrahedra\n", n, t
    printf "  noffset kernel (bench_delaunay3d): %.2f s (cpu %.2f s), %.0f MB peak, %.1f bytes/tet\n", s, c, kb / 1024, kb * 1024 / t
    if (pipe != "n/a") { split(pipe, p, " "); printf "  noffset run pipelines/3d-delaunay.json: %.2f s (cpu %.2f s), %.0f MB peak\n", p[1], p[3], p[2] / 1024 }
    if (ts != "n/a") printf "  tetgen -NEF: %.2f s (cpu %.2f s), %.0f MB peak; ratio wall %.2f, cpu %.2f (target <= 0.67)\n", ts, tc, tkb / 1024, s / ts, c / tc
}'
