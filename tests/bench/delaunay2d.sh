#!/bin/sh
# Benchmark of the 2D Delaunay kernel (issue 3).
#  1. Delaunay triangulation of N points read from a .node file, whole process
#     (`noffset run pipelines/2d-delaunay.json -i F.node -o none`): wall time, user time
#     and peak memory, median of RUNS (default 5) runs, for N uniform random points in the unit
#     square, a sqrt(N) x sqrt(N) lattice (all squares cocircular) and sqrt(N) thin layers
#     of rectangles of aspect 1e4; the same for the kernel alone (bench_delaunay2d) and
#     for CGAL's Delaunay_triangulation_2 (built here when Debian's libcgal-dev is
#     installed).  Shewchuk's Triangle has no Debian package (libtriangle-dev has no
#     candidate), so it is not measured.  Targets: faster than both peers, < 100 bytes per
#     triangle at peak, grid and layers < 2x the random time.  The reader and the kernel's
#     bulk steps use both cores, so the comparison with the peers is by wall time ("x
#     cgal": our wall time over CGAL's, measured in the same run); the ratios to the random
#     input are given for wall and user time.
#  2. 2d-isotropic on every 2D geometry of the shared set: time and points added.
#   BUILD=build sh tests/bench/delaunay2d.sh [N] [RUNS]
BUILD=${BUILD:-build}
N=${1:-1000000}
RUNS=${2:-5}
bench=$BUILD/bench/bench_delaunay2d
noffset=$BUILD/bin/noffset
[ -x "$bench" ] || { echo "delaunay2d: $bench is not built (make bench)"; exit 1; }
[ -x "$noffset" ] || { echo "delaunay2d: $noffset is not built"; exit 1; }
[ -x /usr/bin/time ] || { echo "delaunay2d: /usr/bin/time is missing (apt-get install time)"; exit 1; }
dir=$BUILD/bench/delaunay2d
mkdir -p "$dir"

cgal=$dir/cgal_delaunay2d
if [ ! -x "$cgal" ] && [ -f /usr/include/CGAL/Delaunay_triangulation_2.h ]; then
    ${CXX:-g++} -O2 -DNDEBUG -o "$cgal" tests/bench/cgal_delaunay2d.cpp -lgmp -lmpfr ||
        echo "delaunay2d: could not build the CGAL peer"
fi

# median of RUNS runs of a command (by wall time): prints "wall user peak_kb".  On a shared
# machine user time is the steadier figure, so the ratios to random input use it.
measure() {
    i=0
    : >"$dir/runs.txt"
    while [ $i -lt "$RUNS" ]; do
        /usr/bin/time -f "%e %U %M" -o "$dir/time.txt" "$@" >"$dir/out.txt" 2>&1 || {
            echo "FAILED"; tail -n 3 "$dir/out.txt" >&2; return 1; }
        cat "$dir/time.txt" >>"$dir/runs.txt"
        i=$((i + 1))
    done
    sort -n "$dir/runs.txt" | awk '{w[NR] = $1; u[NR] = $2; m[NR] = $3}
        END {k = int((NR + 1) / 2); print w[k], u[k], m[k]}'
}

echo "delaunay2d: $N points, median of $RUNS runs (wall s / user s / peak MB / bytes per triangle)"
for kind in random grid layers; do
    node=$dir/$kind$N.node
    [ -f "$node" ] || "$bench" --generate "$kind" "$N" "$node" || exit 1
    tris=$("$bench" "$node" | sed -n 's/.*triangles \([0-9]*\).*/\1/p')
    for tool in cgal noffset kernel; do
        case $tool in
        noffset) r=$(measure "$noffset" run pipelines/2d-delaunay.json -i "$node" -o none) ;;
        kernel) r=$(measure "$bench" "$node") ;;
        cgal) if [ -x "$cgal" ]; then r=$(measure "$cgal" "$node"); else r="n/a"; fi ;;
        esac
        echo "$kind $tool $tris $r"
    done
done | awk '
    $4 == "n/a" { printf "  %-7s %-8s not available\n", $1, $2; next }
    { wall[$1 "," $2] = $4; user[$1 "," $2] = $5
      printf "  %-7s %-8s %6.2f s  %6.2f s  %6.0f MB  %5.1f B/tri", $1, $2, $4, $5, $6 / 1024, $6 * 1024 / $3
      if ($2 != "cgal" && wall[$1 ",cgal"] > 0) printf "  %.2fx cgal", $4 / wall[$1 ",cgal"]
      if ($1 != "random" && user["random," $2] > 0)
          printf "  (%.2fx random wall, %.2fx user)", $4 / wall["random," $2], $5 / user["random," $2]
      printf "\n" }'

echo "2d-isotropic on the shared 2D geometries (time, points, points added by 2d-conforming):"
for g in ../shared/geometry/*.poly; do
    [ -f "$g" ] || continue
    [ "$(awk '!/^#/ && NF {print $2; exit}' "$g")" = 2 ] || continue
    name=$(basename "$g" .poly)
    case " $seen " in *" $name "*) continue ;; esac
    seen="$seen $name"
    "$noffset" run pipelines/2d-isotropic.json -i "$g" -o none -v >"$dir/iso.txt" 2>&1 || {
        echo "  $name: FAILED: $(tail -n 1 "$dir/iso.txt")"; continue; }
    added=$(sed -n 's/.*2d-conforming: info: \([0-9]*\) points added.*/\1/p' "$dir/iso.txt")
    total=$(sed -n 's/^total \([0-9.]*\) ms, \([0-9]*\) points.*/\1 ms, \2 points/p' "$dir/iso.txt")
    echo "  $name: $total, $added added"
done
