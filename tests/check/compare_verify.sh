#!/bin/sh
# `noffset check` against the independent verifier (../shared/tools/verify/verify.py) on
# the hand-written meshes of tests/data/check/ (each with its known verdict) and on larger
# random ones: Qhull Delaunay meshes in 2D and 3D, the same with one edge flipped, and
# TetGen meshes of a shared 3D geometry with and without its optimisation (-O0).
# Every verdict (exit code 0 pass / 1 fail) must agree; the hand-written ones must also
# match the verdict recorded below.
top=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-build}
NOFFSET="$top/$BUILD/bin/noffset"
VERIFY=${VERIFY:-$top/../shared/tools/verify/verify.py}
PY=/usr/bin/python3
data="$top/tests/data/check"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
have_verify=1
[ -f "$VERIFY" ] && [ -x "$PY" ] || have_verify=0
[ $have_verify = 1 ] || echo "note: $VERIFY not found, checking recorded verdicts only"

# known verdicts of the hand-written meshes (0 = BMCDT, 1 = not)
expected() {
    case $1 in
    square_cocircular | square_other_diagonal | kite_delaunay | segment_present | \
        interface_one_region | grid_two_regions | kuhn_cube) echo 0 ;;
    *) echo 1 ;;
    esac
}

compare() { # name file [expected]   (GEOM=file: also check conformity to it)
    name=$1 file=$2 want=${3:-}
    "$NOFFSET" check "$file" ${GEOM:+--geometry "$GEOM"} >"$tmp/out" 2>&1
    got=$?
    ref=""
    if [ $have_verify = 1 ]; then
        "$PY" "$VERIFY" "$file" >"$tmp/ref" 2>&1
        ref=$?
    fi
    ok=1
    [ "$got" -le 1 ] || ok=0
    [ -z "$ref" ] || [ "$got" = "$ref" ] || ok=0
    [ -z "$want" ] || [ "$got" = "$want" ] || ok=0
    if [ $ok = 1 ]; then
        echo "ok   $name (noffset $got, verify.py ${ref:--}${want:+, expected $want})"
    else
        echo "FAIL $name (noffset $got, verify.py ${ref:--}${want:+, expected $want})"
        sed 's/^/    | /' "$tmp/out" | head -n 12
        [ -z "$ref" ] || grep -E '^\[|VERDICT' "$tmp/ref" | sed 's/^/    ref| /'
        fails=$((fails + 1))
    fi
}

for f in "$data"/*.msh; do
    n=$(basename "$f" .msh)
    compare "$n" "$f" "$(expected "$n")"
done

# random meshes (numpy/scipy from Debian's python3)
if [ -x "$PY" ] && "$PY" -c 'import scipy.spatial' 2>/dev/null; then
    "$PY" - "$tmp" <<'PYEOF'
import sys
import numpy as np
from scipy.spatial import Delaunay
out = sys.argv[1]

def write(path, pts, cells, dim):
    with open(path, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(pts))
        for i, p in enumerate(pts):
            z = p[2] if dim == 3 else 0.0
            f.write("%d %.17g %.17g %.17g\n" % (i + 1, p[0], p[1], z))
        f.write("$EndNodes\n$Elements\n%d\n" % len(cells))
        t = 2 if dim == 2 else 4
        for i, c in enumerate(cells):
            f.write("%d %d 2 1 1 %s\n" % (i + 1, t, " ".join(str(v + 1) for v in c)))
        f.write("$EndElements\n")

rng = np.random.default_rng(20261213)
p2 = rng.random((3000, 2))
d2 = Delaunay(p2)
write(out + "/random2d.msh", p2, d2.simplices, 2)
# flip one interior edge whose quad is convex
s = d2.simplices.copy()
for t in range(len(s)):
    for k in range(3):
        n = d2.neighbors[t][k]
        if n < 0:
            continue
        a, b = s[t][(k + 1) % 3], s[t][(k + 2) % 3]
        c = s[t][k]
        d = [v for v in s[n] if v != a and v != b][0]
        def o(p, q, r):
            return (p2[q][0]-p2[p][0])*(p2[r][1]-p2[p][1]) - (p2[q][1]-p2[p][1])*(p2[r][0]-p2[p][0])
        if o(c, d, a) * o(c, d, b) < 0 and abs(o(a, b, c)) > 1e-6 and abs(o(a, b, d)) > 1e-6:
            s[t] = [c, a, d] if o(c, a, d) > 0 else [c, d, a]
            s[n] = [c, d, b] if o(c, d, b) > 0 else [c, b, d]
            break
    else:
        continue
    break
write(out + "/random2d_flipped.msh", p2, s, 2)
# a 2D mesh with a cocircular lattice part (exact ties) and two regions by id
g = np.array([(i / 30.0, j / 30.0) for j in range(31) for i in range(31)])
dg = Delaunay(g)
write(out + "/lattice2d.msh", g, dg.simplices, 2)
p3 = rng.random((1500, 3))
d3 = Delaunay(p3)
t3 = d3.simplices.copy()
# Qhull does not orient its simplices: make each positive (orient3d(v0..v3) > 0)
m = np.stack([p3[t3[:, k]] - p3[t3[:, 3]] for k in range(3)], axis=1)
neg = np.linalg.det(m) < 0
t3[neg, 1], t3[neg, 2] = t3[neg, 2].copy(), t3[neg, 1].copy()
write(out + "/random3d.msh", p3, t3, 3)
PYEOF
    for n in random2d random2d_flipped lattice2d random3d; do
        case $n in random2d_flipped) w=1 ;; *) w= ;; esac
        compare "$n" "$tmp/$n.msh" $w
    done
else
    echo "note: scipy not available, random meshes skipped"
fi

# TetGen on 3D geometries (a shared one, and verify.py's two-region boxes): with the
# default optimisation and with -O0
for geo in "$top/../shared/geometry/cube-corner.poly" "$(dirname "$VERIFY")/tests/data/boxes.poly"; do
    command -v tetgen >/dev/null 2>&1 && [ -f "$geo" ] || continue
    gn=$(basename "$geo" .poly)
    for flags in pqAO0 pqA pA pqAO0a0.0005; do
        b=${gn}_$(echo "$flags" | tr . _)
        cp "$geo" "$tmp/$b.poly"
        (cd "$tmp" && tetgen -Q"$flags" "$b.poly" >/dev/null 2>&1)
        if [ -f "$tmp/$b.1.node" ]; then
            compare "tetgen-$gn-$flags" "$tmp/$b.1.node"
            GEOM=$geo compare "tetgen-$gn-$flags --geometry" "$tmp/$b.1.node"
        fi
    done
done

# meshes of shared 2D geometries made by the shipped isotropic pipeline, checked against
# their geometry (noffset check --geometry / verify.py --pslg); skipped when the pipeline
# cannot run in this tree
# (the anisotropic flow with normal offsetting is written here, so the test does not
# depend on which flows are shipped)
cat >"$tmp/noffset.json" <<'JSON'
{"pipeline": "check-noffset", "dimension": 2,
 "stages": [{"plugin": "2d-boundary"}, {"plugin": "2d-noffset"},
            {"plugin": "2d-triangulation"}, {"plugin": "2d-bmcdt"}],
 "outputs": [{"path": "{name}.msh", "format": "msh22"}]}
JSON
# the same without the Delaunisation stage: layer triangles that are usually not a BMCDT
sed 's/, {"plugin": "2d-bmcdt"}//' "$tmp/noffset.json" >"$tmp/layers.json"
for job in isotropic:nmos isotropic:locos isotropic:corner-tests noffset:thin-oxide \
    noffset:trench-igbt layers:nmos layers:locos; do
    flow=${job%%:*} g=${job#*:}
    pipe="$top/pipelines/2d-isotropic.json"
    [ $flow = isotropic ] || pipe="$tmp/$flow.json"
    poly="$top/../shared/geometry/$g.poly"
    [ -f "$pipe" ] && [ -f "$poly" ] || continue
    if "$NOFFSET" run "$pipe" -i "$poly" -o "$tmp/$g.msh" --format msh22 -q >/dev/null 2>&1; then
        "$NOFFSET" check "$tmp/$g.msh" --geometry "$poly" >"$tmp/out" 2>&1
        got=$?
        ref=-
        if [ $have_verify = 1 ]; then
            "$PY" "$VERIFY" "$tmp/$g.msh" --pslg "$poly" >/dev/null 2>&1
            ref=$?
        fi
        if [ "$got" -le 1 ] && { [ "$ref" = - ] || [ "$got" = "$ref" ]; }; then
            echo "ok   $flow-$g --geometry (noffset $got, verify.py $ref)"
        else
            echo "FAIL $flow-$g --geometry (noffset $got, verify.py $ref)"
            sed 's/^/    | /' "$tmp/out" | head -n 12
            fails=$((fails + 1))
        fi
        # one triangle relabelled into another region: conformity must fail
        "$PY" - "$tmp/$g.msh" "$tmp/$g-relabel.msh" <<'PYEOF'
import sys
lines = open(sys.argv[1]).read().split("\n")
i0 = lines.index("$Elements") + 2
tri = [i for i in range(i0, lines.index("$EndElements")) if lines[i].split()[1] == "2"]
tags = sorted({lines[i].split()[3] for i in tri})
f = lines[tri[0]].split()
other = [t for t in tags if t != f[3]][0]
f[3] = f[4] = other
lines[tri[0]] = " ".join(f)
open(sys.argv[2], "w").write("\n".join(lines))
PYEOF
        "$NOFFSET" check "$tmp/$g-relabel.msh" --geometry "$poly" >"$tmp/out" 2>&1
        got=$?
        if [ $got = 1 ] && grep -q "^conformity:  FAIL" "$tmp/out"; then
            echo "ok   $flow-$g relabelled element fails conformity"
        else
            echo "FAIL $flow-$g relabelled element (noffset $got)"
            sed 's/^/    | /' "$tmp/out" | head -n 6
            fails=$((fails + 1))
        fi
    else
        echo "note: pipeline could not mesh $g, skipped"
    fi
done

[ $fails = 0 ]
