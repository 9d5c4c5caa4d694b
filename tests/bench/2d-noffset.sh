#!/bin/sh
# Benchmark of the complete 2D flow (pipelines/2d-noffset.json, issue 6).
#  1. every public 2D geometry with its suggested sizes: end-to-end CPU time (user +
#     system, median of RUNS runs) and wall time, the wall times of 2d-noffset, 2d-bmcdt,
#     2d-refine and the exact check, points, triangles, peak memory and bytes per triangle;
#  2. efficiency on trench-igbt: points of the anisotropic flow against an isotropic BMCDT
#     with the same resolution normal to the channel interface (its boundary grid there as
#     fine as the first layer): pipelines/2d-isotropic.json as shipped (Gabriel edges
#     only), and the same followed by 2d-bmcdt + 2d-refine with 2d-noffset.json's
#     parameters (same quality and size criteria, graded away from the interface);
#  3. scaling on trench-igbt: hloc, hglob and maxedgelength divided by s, so that the mesh
#     grows from ~10^4 to ~10^6 points; CPU time / (n log2 n) shows the growth.
# Targets (issue 6): < 50 ms for the suggested sizes, < 3 s and < 300 bytes per triangle
# at 10^6 points.  Benchmarks measure; they never fail on a figure.
#   BUILD=build sh tests/bench/2d-noffset.sh [RUNS] [SCALES]
BUILD=${BUILD:-build}
RUNS=${1:-3}
SCALES=${2:-"1 2 4 8 16 32"}
top=$(cd "$(dirname "$0")/../.." && pwd)
noffset=$top/$BUILD/bin/noffset
geo=${NOF_GEOMETRY_DIR:-$(cd "$top/.." && pwd)/shared/geometry}
[ -x "$noffset" ] || { echo "2d-noffset: $noffset is not built"; exit 1; }
[ -x /usr/bin/time ] || { echo "2d-noffset: /usr/bin/time is missing (apt-get install time)"; exit 1; }
dir=$top/$BUILD/bench/2d-noffset
mkdir -p "$dir"

# one run: prints "cpu_ms bmcdt_ms refine_ms points triangles peak_kb noffset_ms check_ms
# wall_ms"; cpu_ms is the user + system time of /usr/bin/time and the run it waited for
# (getrusage in microseconds; time's own %U %S have 10 ms steps), peak_kb time's %M (a
# child of the interpreter would inherit its resident size), the stage and check times
# are the wall times of the report
run_once() { # pipeline geometry
    /usr/bin/python3 - "$noffset" "$1" "$2" "$dir" <<'EOF'
import json, os, sys
exe, pipe, geo, d = sys.argv[1:5]
log = os.open(d + "/run.log", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
pid = os.posix_spawn("/usr/bin/time", ["/usr/bin/time", "-f", "%M", "-o", d + "/time.txt", exe,
                                       "run", pipe, "-i", geo, "-o", "none", "--report",
                                       d + "/report.json", "-q"], os.environ,
                     file_actions=[(os.POSIX_SPAWN_DUP2, log, 1), (os.POSIX_SPAWN_DUP2, log, 2)])
_, status, ru = os.wait4(pid, 0)
if status != 0:
    print("failed: " + (open(d + "/run.log").read().strip().splitlines() or ["?"])[-1])
    sys.exit(0)
r = json.load(open(d + "/report.json"))
st = {s["plugin"]: s for s in r["stages"]}
ms = lambda p: 1e3 * st[p]["wall_s"] if p in st else 0
print(f"{1e3 * (ru.ru_utime + ru.ru_stime):.2f} {ms('2d-bmcdt'):.2f} {ms('2d-refine'):.2f} "
      f"{r['mesh']['points']} {r['mesh']['elements']} {open(d + '/time.txt').read().split()[-1]} "
      f"{ms('2d-noffset'):.2f} {1e3 * r['check'].get('wall_s', 0):.2f} {1e3 * r['total_s']:.2f}")
EOF
}

# median of RUNS runs (by CPU time) of run_once
run_median() {
    i=0
    : >"$dir/runs.txt"
    while [ "$i" -lt "$RUNS" ]; do
        run_once "$1" "$2" >>"$dir/runs.txt"
        grep -q '^failed' "$dir/runs.txt" && { tail -n 1 "$dir/runs.txt"; return 0; }
        i=$((i + 1))
    done
    sort -n "$dir/runs.txt" | sed -n "$(( (RUNS + 1) / 2 ))p"
}

echo "1. suggested sizes (median of $RUNS runs)"
printf "%-16s %10s %10s %10s %10s %10s %10s %9s %10s %9s %8s\n" geometry cpu_ms wall_ms noffset_ms bmcdt_ms refine_ms check_ms points triangles peak_MB B/tri
for poly in "$geo"/*.poly; do
    name=$(basename "$poly" .poly)
    grep -q '"dimension": 2' "$geo/$name.json" 2>/dev/null || continue
    set -- $(run_median "$top/pipelines/2d-noffset.json" "$poly")
    [ "$1" = failed: ] && { echo "$name: $*"; continue; }
    printf "%-16s %10s %10s %10s %10s %10s %10s %9s %10s %9.1f %8.0f\n" "$name" "$1" "$9" "$7" "$2" \
        "$3" "$8" "$4" "$5" "$(echo "$6 / 1024" | bc -l)" "$(echo "$6 * 1024 / $5" | bc -l)"
done

echo
echo "2. efficiency on trench-igbt: anisotropic flow vs isotropic BMCDT, same normal resolution"
/usr/bin/python3 - "$geo/trench-igbt.json" "$top/pipelines/2d-isotropic.json" "$dir/iso.json" \
    "$top/pipelines/2d-noffset.json" "$dir/iso-refined.json" <<'EOF'
import json, sys
sg = json.load(open(sys.argv[1]))["suggested"]
p = json.load(open(sys.argv[2]))
q = json.load(open(sys.argv[4]))
itf = [dict(i) for i in sg["interfaces"]]
for i in itf:
    if i.get("sides"):  # the layered interface: grid as fine as the first layer
        i["hglob"] = i["hloc"]
p["sizing"] = {"global": sg["global"], "interfaces": itf, "regions": sg["regions"]}
p.pop("outputs", None)
json.dump(p, open(sys.argv[3], "w"), indent=1)
keep = [st for st in q["stages"] if st["plugin"] in ("2d-bmcdt", "2d-refine")]
p["stages"] = [st for st in p["stages"] if st["plugin"] in ("2d-boundary", "2d-cdt")] + keep
json.dump(p, open(sys.argv[5], "w"), indent=1)
EOF
set -- $(run_once "$top/pipelines/2d-noffset.json" "$geo/trench-igbt.poly")
aniso=$4
set -- $(run_once "$dir/iso.json" "$geo/trench-igbt.poly")
iso=$4
set -- $(run_once "$dir/iso-refined.json" "$geo/trench-igbt.poly")
isor=$4
echo "anisotropic (2d-noffset.json):                       $aniso points"
echo "isotropic, 2d-isotropic.json with hglob = hloc:      $iso points ($(echo "$iso / $aniso" | bc -l | cut -c1-5) x)"
echo "isotropic, the same + 2d-bmcdt + 2d-refine:          $isor points ($(echo "$isor / $aniso" | bc -l | cut -c1-5) x)"

echo
echo "3. scaling on trench-igbt (sizes / s)"
printf "%6s %10s %10s %10s %10s %10s %10s %10s %10s %9s %8s %12s\n" s cpu_ms wall_ms noffset_ms bmcdt_ms refine_ms check_ms points triangles peak_MB B/tri "us/(n lg n)"
for s in $SCALES; do
    /usr/bin/python3 - "$geo/trench-igbt.json" "$top/pipelines/2d-noffset.json" "$s" "$dir/scaled.json" <<'EOF'
import json, sys
sg = json.load(open(sys.argv[1]))["suggested"]
p, s = json.load(open(sys.argv[2])), float(sys.argv[3])
def sc(d):
    return {k: (v / s if k in ("hloc", "hglob", "maxedgelength") else v) for k, v in d.items()}
p["sizing"] = {"global": sc(sg["global"]), "interfaces": [sc(i) for i in sg["interfaces"]],
               "regions": [sc(r) for r in sg["regions"]]}
p.pop("outputs", None)
json.dump(p, open(sys.argv[4], "w"), indent=1)
EOF
    set -- $(run_once "$dir/scaled.json" "$geo/trench-igbt.poly")
    [ "$1" = failed: ] && { echo "s=$s: $*"; continue; }
    printf "%6s %10s %10s %10s %10s %10s %10s %10s %10s %9.1f %8.0f %12.4f\n" "$s" "$1" "$9" "$7" "$2" \
        "$3" "$8" "$4" "$5" "$(echo "$6 / 1024" | bc -l)" "$(echo "$6 * 1024 / $5" | bc -l)" \
        "$(echo "1000 * $1 / ($4 * l($4) / l(2))" | bc -l)"
done
