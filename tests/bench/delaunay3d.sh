#!/bin/sh
# Benchmark: 3D Delaunay of N random points in the unit cube read from a .node file
# (default N = 10^6), whole-process wall time, CPU time (user + sys) and peak memory,
# against Debian's `tetgen -NEF` on the same file.  Target (issue 8): at most 2/3 of
# TetGen's time and under 150 bytes per tetrahedron at peak.
# The three programs run RUNS times (default 3) interleaved, so that load from other jobs
# hits all of them alike; each figure is the median over the runs, and the ratios are
# those of the medians.
#   BUILD=build RUNS=3 sh tests/bench/delaunay3d.sh [N]
BUILD=${BUILD:-build}
RUNS=${RUNS:-3}
N=${1:-1000000}
bench=$BUILD/bench/bench_delaunay3d
[ -x "$bench" ] || { echo "delaunay3d: $bench is not built (make bench)"; exit 1; }
[ -x /usr/bin/time ] || { echo "delaunay3d: /usr/bin/time is missing (apt-get install time)"; exit 1; }
dir=$BUILD/bench/delaunay3d
mkdir -p "$dir"
node=$dir/random$N.node
[ -f "$node" ] || "$bench" --generate "$N" "$node" || exit 1

measure() { # label command... -> appends "wall_s peak_kb cpu_s" to $dir/label.runs
            # (cpu = user + sys: fairer on a machine shared with other jobs)
    label=$1
    shift
    /usr/bin/time -f "%e %M %U %S" -o "$dir/time.txt" "$@" >"$dir/$label.out" 2>&1 || {
        echo "delaunay3d: $label failed:"; tail -n 5 "$dir/$label.out"; return 1; }
    awk '{ printf "%s %s %.2f\n", $1, $2, $3 + $4 }' "$dir/time.txt" >>"$dir/$label.runs"
}

# median of column $2 of file $1
median() { sort -n -k"$2" "$1" | awk -v c="$2" '{ v[NR] = $c } END {
    if (NR == 0) print "n/a"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

noffset=$BUILD/bin/noffset
pipe=0
if [ -x "$noffset" ] && [ -f pipelines/3d-delaunay.json ]; then pipe=1; fi
peer=0
if command -v tetgen >/dev/null 2>&1; then
    peer=1
    cp "$node" "$dir/peer.node"
fi
rm -f "$dir/noffset.runs" "$dir/pipeline.runs" "$dir/tetgen.runs"
r=0
while [ $r -lt "$RUNS" ]; do
    measure noffset "$bench" "$node" || exit 1
    [ $pipe = 1 ] && { measure pipeline "$noffset" run pipelines/3d-delaunay.json -i "$node" -o none || pipe=0; }
    [ $peer = 1 ] && { measure tetgen tetgen -NEFQ "$dir/peer.node" || exit 1; }
    r=$((r + 1))
done
tets=$(sed -n 's/.*tets \([0-9]*\).*/\1/p' "$dir/noffset.out")
our_s=$(median "$dir/noffset.runs" 1) our_kb=$(median "$dir/noffset.runs" 2) our_cpu=$(median "$dir/noffset.runs" 3)
if [ $pipe = 1 ]; then
    pipe="$(median "$dir/pipeline.runs" 1) $(median "$dir/pipeline.runs" 2) $(median "$dir/pipeline.runs" 3)"
else
    pipe="n/a"
fi
if [ $peer = 1 ]; then
    tg_s=$(median "$dir/tetgen.runs" 1) tg_kb=$(median "$dir/tetgen.runs" 2) tg_cpu=$(median "$dir/tetgen.runs" 3)
else
    tg_s=n/a tg_kb=n/a tg_cpu=n/a
fi
awk -v n="$N" -v t="$tets" -v s="$our_s" -v kb="$our_kb" -v c="$our_cpu" -v ts="$tg_s" \
    -v tkb="$tg_kb" -v tc="$tg_cpu" -v pipe="$pipe" -v runs="$RUNS" 'BEGIN {
    printf "delaunay3d: %d points, %d tetrahedra (medians of %d interleaved runs)\n", n, t, runs
    printf "  noffset kernel (bench_delaunay3d): %.2f s (cpu %.2f s), %.0f MB peak, %.1f bytes/tet\n", s, c, kb / 1024, kb * 1024 / t
    if (pipe != "n/a") { split(pipe, p, " "); printf "  noffset run pipelines/3d-delaunay.json: %.2f s (cpu %.2f s), %.0f MB peak\n", p[1], p[3], p[2] / 1024 }
    if (ts != "n/a") printf "  tetgen -NEF: %.2f s (cpu %.2f s), %.0f MB peak; ratio wall %.2f, cpu %.2f (target <= 0.67)\n", ts, tc, tkb / 1024, s / ts, c / tc
}'
