#!/bin/sh
# Round trips through meshio (the reference reader most users have):
#  1. meshes written by noffset (.msh 4.1, .msh 2.2, .vtu; 2D and 3D, cells split and
#     kept) are read by meshio with the right cells, gmsh:physical tags and names;
#  2. meshio writes them back (gmsh22 / gmsh 4.1 ASCII, vtu ASCII) and noffset's readers
#     read those with the same counts and total measure.
# Uses build/tests/unit/test_io --samples / --read.  Exits non-zero on any failure.
BUILD=${BUILD:-build}
T=$BUILD/tests/unit/test_io
PY=/usr/bin/python3
[ -x "$T" ] || { echo "FAIL: $T not built"; exit 1; }
$PY -c 'import meshio' 2>/dev/null || { echo "FAIL: python3-meshio is not installed (apt-get install python3-meshio)"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$T" --samples "$dir" || { echo "FAIL: writing the samples"; exit 1; }
fail=0

# DEVSIM's subset: exactly these four sections in a .msh 2.2
for f in s2_22.msh s3_22.msh; do
    secs=$(grep '^\$' "$dir/$f" | tr '\n' ' ')
    want='$MeshFormat $EndMeshFormat $PhysicalNames $EndPhysicalNames $Nodes $EndNodes $Elements $EndElements '
    if [ "$secs" = "$want" ]; then echo "ok   $f sections"; else echo "FAIL $f sections: $secs"; fail=1; fi
done

$PY - "$dir" <<'EOF' || fail=1
import sys, meshio, numpy as np
d = sys.argv[1]
names2 = {'si_ox': [1, 1], 'sub_contact': [2, 1], 'outer': [3, 1], 'silicon': [1, 2], 'oxide': [2, 2]}
names3 = {'substrate': [5, 2], 'si_ox': [6, 2], 'silicon': [1, 3], 'oxide': [2, 3]}
# file: (cells {type: count}, physical tags per type, names)
want = {
    's2.msh':    ({'line': 7, 'triangle': 4}, {'line': [1, 2, 2, 3, 3, 3, 3], 'triangle': [1, 1, 2, 2]}, names2),
    's2q.msh':   ({'line': 7, 'triangle': 2, 'quad': 1}, {'line': [1, 2, 2, 3, 3, 3, 3], 'triangle': [1, 1], 'quad': [2]}, names2),
    's2_22.msh': ({'line': 7, 'triangle': 4}, {'line': [1, 2, 2, 3, 3, 3, 3], 'triangle': [1, 1, 2, 2]}, names2),
    's2.vtu':    ({'line': 7, 'triangle': 4}, {'line': [1, 2, 2, 3, 3, 3, 3], 'triangle': [1, 1, 2, 2]}, names2),
    's2q.vtu':   ({'line': 7, 'triangle': 2, 'quad': 1}, {'line': [1, 2, 2, 3, 3, 3, 3], 'triangle': [1, 1], 'quad': [2]}, names2),
    's3.msh':    ({'triangle': 4, 'tetra': 9}, {'triangle': [5, 5, 6, 6], 'tetra': [1] * 6 + [2] * 3}, names3),
    's3_22.msh': ({'triangle': 4, 'tetra': 9}, {'triangle': [5, 5, 6, 6], 'tetra': [1] * 6 + [2] * 3}, names3),
    's3.vtu':    ({'triangle': 4, 'tetra': 9}, {'triangle': [5, 5, 6, 6], 'tetra': [1] * 6 + [2] * 3}, names3),
    's3p.vtu':   ({'triangle': 4, 'tetra': 6, 'wedge': 1}, {'triangle': [5, 5, 6, 6], 'tetra': [1] * 6, 'wedge': [2]}, names3),
}
bad = 0
for f, (cells, tags, names) in want.items():
    m = meshio.read(f"{d}/{f}")
    got_cells, got_tags = {}, {}
    for blk, t in zip(m.cells, m.cell_data['gmsh:physical']):
        got_cells[blk.type] = got_cells.get(blk.type, 0) + len(blk.data)
        got_tags.setdefault(blk.type, []).extend(int(x) for x in t)
    got_names = {k: [int(x) for x in v] for k, v in m.field_data.items()}
    problems = []
    if got_cells != cells: problems.append(f"cells {got_cells}")
    if got_tags != tags: problems.append(f"tags {got_tags}")
    if got_names != names: problems.append(f"names {got_names}")
    if f.endswith('.vtu') and 'layer' not in m.point_data: problems.append("no point layer")
    # orientation as Gmsh defines it: tetrahedra and prisms right-handed (meshio turns
    # VTK wedges, whose base normal points outwards, into Gmsh order when reading)
    for blk in m.cells:
        p = m.points[blk.data]
        if blk.type in ('tetra', 'wedge'):
            det = np.linalg.det(np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]], axis=1))
            if not np.all(det > 0): problems.append(f"{blk.type} orientation {det}")
        if blk.type in ('triangle', 'quad') and f.startswith('s2'):
            cr = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
            if not np.all(cr > 0): problems.append(f"{blk.type} not counter-clockwise")
    if problems:
        print(f"FAIL meshio reads {f}: " + "; ".join(problems)); bad = 1
    else:
        print(f"ok   meshio reads {f}")
    # meshio writes it back in the formats noffset reads (meshio's gmsh 4.1 writer needs
    # the entity tags it only has from a .msh 4.1)
    summary = {'s2.msh': '2 6 4 7 0', 's2q.msh': '2 6 2 7 1', 's2.vtu': '2 6 4 7 0',
               's3.msh': '3 11 9 4 0', 's3p.vtu': '3 11 6 4 1'}.get(f)
    if summary is None:
        continue
    fmts = [('gmsh22', 'msh'), ('vtu', 'vtu')]
    if 'gmsh:dim_tags' in m.point_data:
        fmts.append(('gmsh', 'msh'))
    for fmt, ext in fmts:
        out = f"{d}/back_{f.replace('.', '_')}_{fmt}.{ext}"
        meshio.write(out, m, file_format=fmt, binary=False)
        with open(f"{d}/back.list", "a") as lst:
            lst.write(f"{out} {summary}\n")
sys.exit(bad)
EOF

# VTK itself (what ParaView uses) reads every .vtu without error, with positive cell sizes
if $PY -c 'import vtk' 2>/dev/null; then
    $PY - "$dir" <<'EOF' || fail=1
import sys, vtk
d = sys.argv[1]
bad = 0
for f, (npts, ncells) in {'s2.vtu': (6, 11), 's2q.vtu': (6, 10), 's3.vtu': (11, 13), 's3p.vtu': (11, 11)}.items():
    errors = []
    r = vtk.vtkXMLUnstructuredGridReader()
    r.AddObserver('ErrorEvent', lambda o, e: errors.append(e))
    r.SetFileName(f"{d}/{f}")
    r.Update()
    g = r.GetOutput()
    size = vtk.vtkCellSizeFilter()
    size.SetInputData(g)
    size.Update()
    o = size.GetOutput()
    dim = 3 if f.startswith('s3') else 2
    arr = o.GetCellData().GetArray('Volume' if dim == 3 else 'Area')
    sizes = [arr.GetValue(i) for i in range(o.GetNumberOfCells())
             if o.GetCell(i).GetCellDimension() == dim]
    ok = not errors and r.GetErrorCode() == 0 and g.GetNumberOfPoints() == npts and \
        g.GetNumberOfCells() == ncells and len(sizes) > 0 and min(sizes) > 0
    print(("ok   " if ok else "FAIL ") + f"VTK reads {f}" + ("" if ok else f": {errors} {g.GetNumberOfCells()} {sizes}"))
    bad |= not ok
sys.exit(bad)
EOF
else
    echo "ok   VTK check skipped (python3-vtk9 not installed)"
fi

# noffset reads what meshio wrote: same counts
[ -s "$dir/back.list" ] || { echo "FAIL: meshio wrote nothing back"; exit 1; }
while read -r f want; do
    got=$("$T" --read "$f" 2>&1 | cut -d' ' -f1-5)
    if [ "$got" = "$want" ]; then echo "ok   noffset reads $(basename "$f")"
    else echo "FAIL noffset reads $(basename "$f"): got '$got', want '$want'"; fail=1; fi
done < "$dir/back.list"
# and the same total measure: area 2 in 2D, volume 1.5 in 3D (prism split included)
for f in back_s2_msh_gmsh22.msh back_s2_vtu_vtu.vtu back_s3_msh_gmsh.msh back_s3p_vtu_gmsh22.msh; do
    m=$("$T" --read "$dir/$f" 2>&1 | cut -d' ' -f8)
    case $f in back_s2*) w=2 ;; *) w=1 ;; esac
    [ "$f" = back_s3_msh_gmsh.msh ] && w=1.5
    if [ "$m" = "$w" ]; then echo "ok   measure of $f"; else echo "FAIL measure of $f: '$m', want $w"; fail=1; fi
done
exit $fail
