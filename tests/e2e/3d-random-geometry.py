#!/usr/bin/python3
"""Randomized device-like 3D PLCs for the end-to-end suite (tests/e2e/3d-random.sh).

usage: /usr/bin/python3 3d-random-geometry.py OUTDIR FIRST COUNT [--check] [--jobs J]

Writes gen-<k>.poly + gen-<k>.json (TetGen PLC + sidecar, ../shared/geometry/README-3d.md)
and gen-<k>.volumes.json (each region's intended volume, {"gen-<k>": {"volumes": {..}}}, the
form ../shared/tools/geometry/validate3d.py reads) for k = FIRST .. FIRST+COUNT-1.  Geometry
k depends only on k (seeded by it), so a failing case is reproduced by its number alone.
--check validates every file with the shared checker geomcheck3d.py (tetgen: no
intersections, regions and sides of every facet, watertight region surfaces, volumes equal
to the intended ones) and exits 1 if any fails; --jobs J makes and checks J cases at a time.

The structures are built with the shared builder plc3d.py (a 2D layout of simple cells
extruded along one axis, one material per cell and slab); connected parts of one material
become separate regions, so touching blocks give interfaces between regions.

  k % 6 == 0  layers: substrate, stacked layers (full or partial), boxes on top, steps
              and recesses cut into the top, on an irregular box grid
  k % 6 == 1  embedded: a block with boxes inside, in wells at the top or at a side,
              touching each other (L shapes by overlap), optional cover layer
  k % 6 == 2  trenches: sloped or vertical walls, optional liner and fill, pad layer,
              trenches through the whole block or ending inside it
  k % 6 == 3  steps: a stepped silicon surface (vertical or sloped walls) under
              conformal or planarizing layers
  k % 6 == 4  prisms on top: extruded 2D polygons standing on the substrate (domes of
              faceted arcs, fins, T-gates with overhangs, skylines, gates with spacers),
              through the whole depth or ending inside it
  k % 6 == 5  prisms inside: extruded star-shaped polygons (faceted circles, rounded
              rectangles, stars, L and plus shapes) embedded in a layered block
Every kind has contacts covering part of a face (and a substrate contact at random); the
other outer faces are artificial ("sides" on the domain cuts, "surface" elsewhere).

Sizes.  The overall scale of a case is log-uniform over 1e-3 .. 1e3 um; every length
(hglob, maxedgelength, hloc) scales with it.  Inside a case the thinnest feature (layer
thickness, gap, wall, arc segment; no PLC edge is shorter than half of it) is at least
MIN_FEATURE_RATIO = 1/30 of the largest dimension, drawn log-uniform up to 1/4, and hglob is
1/12 .. 1/5 of the largest dimension.  Why 1/30: an isotropic conforming mesh needs
elements no larger than the local feature size, so the tetrahedra near a feature of
relative size r grow like 1/r^2 (along the faces) to 1/r^3; at 1/30 the flow takes at most
about 0.5 s of CPU per case (median 0.15 s, a few thousand tetrahedra), while the 1/200
pad oxide of the shared trench-isolation does not finish in minutes (docs/3d.md).  The
suite has to run 200 cases in about two minutes on two cores.
"""
import json
import math
import os
import random
import sys

# the shared generators live beside the checkout: <repo>/../shared/tools/geometry
_here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("NOF_SHARED_GEOMETRY_TOOLS",
                                  os.path.join(_here, "..", "..", "..", "shared", "tools", "geometry")))
from plc3d import Layout2D, Structure, faceted_arc, finalize, polygon_area2, write_geometry  # noqa: E402

MIN_FEATURE_RATIO = 1.0 / 30.0
MATERIALS = ("Silicon", "Oxide", "PolySilicon", "Nitride")


class Reject(Exception):
    """The drawn shape breaks a rule (pinched surface, too thin); draw again."""


def log_uniform(R, lo, hi):
    return math.exp(R.uniform(math.log(lo), math.log(hi)))


class Case:
    """Random scale, feature floor and the parts every kind shares."""

    def __init__(self, k, R, kind):
        self.k, self.R, self.kind = k, R, kind
        self.s = log_uniform(R, 1e-3, 1e3)          # overall scale (um per unit)
        self.L = R.uniform(1.0, 4.0)                # largest dimension in units
        self.fmin = self.L * log_uniform(R, MIN_FEATURE_RATIO, 0.25)
        # contacts: (name, (lo, hi)[, cells]): the outer facets with their centroid in the
        # box (and of one of the layout cells)
        self.contacts = []
        self.description = ""

    def thick(self, hi):
        """A feature size between the floor and hi (units)."""
        return log_uniform(self.R, self.fmin, max(hi, self.fmin * 1.0001))


# ------------------------------------------------------------------ regions from materials
def cell_adjacency(lay):
    """Neighbour cells across each layout edge and the cells on the layout's boundary."""
    lay.resolve_tjunctions()
    dedges = lay.check_partition()
    nbr = {c: set() for c, _ in lay.cells}
    outer = set()
    for (a, b), c in dedges.items():
        o = dedges.get((b, a))
        if o is None:
            outer.add(c)
        else:
            nbr[c].add(o)
    return nbr, outer


def assign_regions(lay, mats):
    """mats: per slab, cell -> material or None.  Every connected (cell, slab) set of one
    material is a region; enclosed voids (which the format forbids: no holes) become
    oxide.  Returns labels per slab (cell -> region name or None) and [(name, material)]."""
    nbr, outer = cell_adjacency(lay)
    cells = [c for c, _ in lay.cells]
    ns = len(mats)
    nodes = [(c, k) for k in range(ns) for c in cells]

    def neighbours(c, k):
        for o in sorted(nbr[c]):
            yield o, k
        if k > 0:
            yield c, k - 1
        if k < ns - 1:
            yield c, k + 1

    def components(pred):
        seen, comps = set(), []
        for n in nodes:
            if n in seen or not pred(n):
                continue
            comp, stack = [], [n]
            seen.add(n)
            while stack:
                c, k = stack.pop()
                comp.append((c, k))
                for m in neighbours(c, k):
                    if m not in seen and pred(m) and mats[m[1]][m[0]] == mats[k][c]:
                        seen.add(m)
                        stack.append(m)
            comps.append(comp)
        return comps

    for comp in components(lambda n: mats[n[1]][n[0]] is None):
        if not any(c in outer or k in (0, ns - 1) for c, k in comp):
            for c, k in comp:
                mats[k][c] = "Oxide"
    comps = components(lambda n: mats[n[1]][n[0]] is not None)
    count = {}
    labels = [dict.fromkeys(cells) for _ in range(ns)]
    regions = []
    for comp in comps:
        mat = mats[comp[0][1]][comp[0][0]]
        count[mat] = count.get(mat, 0) + 1
        name = mat.lower() + ("" if count[mat] == 1 else str(count[mat]))
        regions.append((name, mat))
        for c, k in comp:
            labels[k][c] = name
    return labels, regions


def region_volumes(lay, breaks, labels):
    area = {c: abs(polygon_area2([lay.pts[i] for i in ids])) / 2 for c, ids in lay.cells}
    vol = {}
    for k, lab in enumerate(labels):
        for c, r in lab.items():
            if r is not None:
                vol[r] = vol.get(r, 0.0) + area[c] * (breaks[k + 1] - breaks[k])
    return vol


def manifold_errors(pts, facets):
    """Each region's surface and the outer surface must be 2-manifolds: every edge in
    exactly two of its facets, and the facets around each vertex one fan (no two boxes of
    one region, or two voids, meeting in an edge or a vertex only)."""
    by_side = {}
    for fi, f in enumerate(facets):
        ra, rb = f["regions"]
        for r in (ra, rb):
            by_side.setdefault(r, []).append(fi)
    errs = []
    for r, fl in by_side.items():
        edges, at = {}, {}
        for fi in fl:
            vs = facets[fi]["verts"]
            for i in range(len(vs)):
                e = tuple(sorted((vs[i], vs[(i + 1) % len(vs)])))
                edges.setdefault(e, []).append(fi)
                at.setdefault(vs[i], set()).add(fi)
        if any(len(v) != 2 for v in edges.values()):
            errs.append(f"region {r}: edge shared by {max(len(v) for v in edges.values())} facets")
            continue
        for v, fs in at.items():
            parent = {fi: fi for fi in fs}

            def find(x):
                while parent[x] != x:
                    parent[x] = parent[parent[x]]
                    x = parent[x]
                return x
            for e, pair in edges.items():
                if v in e:
                    parent[find(pair[0])] = find(pair[1])
            if len({find(fi) for fi in fs}) > 1:
                errs.append(f"region {r}: surface pinched at a vertex")
                break
    return errs


# ------------------------------------------------------------------ markers and sidecar
def marker_function(case, box):
    """Facet -> boundary name: interfaces by region pair, contacts by their boxes, the
    domain cuts "sides", the bottom "substrate"/"bottom", the rest "surface"."""
    s, tol = case.s, 1e-9 * case.s * case.L
    lo, hi = [b * s for b in box[0]], [b * s for b in box[1]]
    used = {}

    def marker(ra, rb, info):
        c, n = info["centroid"], info["normal"]
        if rb is not None:
            a, b = sorted((ra, rb))
            name = f"{a}_{b}"
            kind = "interface"
        else:
            name, kind = None, None
            for cname, (clo, chi), *cells in case.contacts:
                if all(clo[i] * s - tol <= c[i] <= chi[i] * s + tol for i in range(3)) and \
                        (not cells or info["cells"][0] in cells[0]):
                    name, kind = cname, "contact"
                    break
            if name is None:
                ax = int(max(range(3), key=lambda i: abs(n[i])))
                if abs(abs(n[ax]) - 1) < 1e-12 and ax == 2 and abs(c[2] - lo[2]) < tol:
                    name = "substrate" if case.substrate_contact else "bottom"
                    kind = "contact" if case.substrate_contact else "artificial"
                elif abs(abs(n[ax]) - 1) < 1e-12 and ax < 2 and \
                        (abs(c[ax] - lo[ax]) < tol or abs(c[ax] - hi[ax]) < tol):
                    name, kind = "sides", "artificial"
                else:
                    name, kind = "surface", "artificial"
        used.setdefault(name, kind)
        return name
    return marker, used


def suggested(case, regions, bounds, region_mat):
    """The sidecar's suggested sizes, all scaled with the case."""
    R, s, L = case.R, case.s, case.L
    hg = L * R.uniform(1 / 12, 1 / 5)
    out = {"global": dict(hloc=case.fmin / 5 * s, factor=1.3, maxlevel=10,
                          hglob=hg * s, maxangle=150),
           "interfaces": [], "regions": []}
    for b, kind in bounds:
        if kind == "interface" and R.random() < 0.5:
            a, c = b.split("_", 1)
            out["interfaces"].append(dict(boundary=b, hloc=case.fmin / 5 * s, factor=R.uniform(1.2, 1.5),
                                          maxlevel=R.randint(4, 12), hglob=hg * R.uniform(0.6, 1.0) * s,
                                          sides=[r for r in (a, c) if region_mat[r] == "Silicon"] or [a]))
    for r, _ in regions:
        out["regions"].append(dict(region=r, maxedgelength=hg * R.uniform(0.8, 2.0) * s))
    return out


def emit(case, out, lay, plane, axis, breaks, mats, box):
    """Regions, markers, sizes; the PLC and its sidecar written through plc3d."""
    name = f"gen-{case.k}"
    s = case.s
    labels, regions = assign_regions(lay, mats)
    region_mat = dict(regions)
    vol = {r: v * s ** 3 for r, v in region_volumes(lay, breaks, labels).items()}
    # the layout and breaks in um: the scale goes into the coordinates themselves
    lay.pts = [(u * s, v * s) for u, v in lay.pts]
    lay.scale *= s
    lay._key = {}
    st = Structure(name, lay, plane, axis, [b * s for b in breaks], labels)
    marker, used = marker_function(case, box)
    pts, facets = finalize(st, marker)
    errs = manifold_errors(pts, facets)
    if errs:
        raise Reject(errs[0])
    shortest = min(math.dist(pts[f["verts"][i] - 1], pts[f["verts"][i - 1] - 1])  # ids from 1
                   for f in facets for i in range(len(f["verts"])))
    if shortest < 0.5 * case.fmin * s:
        raise Reject(f"edge of {shortest:.3g} below the feature floor")
    order = {"interface": 0, "contact": 1, "artificial": 2}
    bounds = sorted(used.items(), key=lambda kv: (order[kv[1]], kv[0]))
    sugg = suggested(case, regions, bounds, region_mat)
    desc = (f"Randomized {case.kind} structure number {case.k} (tests/e2e/3d-random-geometry.py): "
            f"{case.description}. Scale {s:.3g} um per unit, largest dimension {case.L * s:.3g} um, "
            f"thinnest feature at least {case.fmin * s:.3g} um.")
    write_geometry(out, name, st, regions, bounds, marker, sugg, desc,
                   f"Randomized {case.kind}, scale {s:.3g}.")
    with open(os.path.join(out, name + ".volumes.json"), "w") as fh:
        json.dump({name: {"volumes": vol}}, fh, indent=1)
        fh.write("\n")
    return name


# ------------------------------------------------------------------ box grids (kinds 0, 1)
class Lattice:
    """Coordinates along one axis, no two closer than the feature floor."""

    def __init__(self, lo, hi, fmin):
        self.v, self.fmin = [lo, hi], fmin

    def snap(self, x):
        near = min(self.v, key=lambda c: abs(c - x))
        if abs(near - x) < self.fmin:
            return near
        self.v.append(x)
        self.v.sort()
        return x

    def interval(self, a, b):
        a, b = self.snap(a), self.snap(b)
        if b - a < self.fmin:
            raise Reject("interval collapsed")
        return a, b


def grid_emit(case, out, W, D, boxes, lat):
    """boxes: painted in order, (x0, x1, y0, y1, z0, z1, material or None)."""
    xs, ys, zs = lat[0].v, lat[1].v, lat[2].v
    lay = Layout2D(case.L)
    for i in range(len(xs) - 1):
        for j in range(len(ys) - 1):
            lay.rect(f"c{i}_{j}", xs[i], ys[j], xs[i + 1], ys[j + 1])
    mats = []
    for k in range(len(zs) - 1):
        zc = 0.5 * (zs[k] + zs[k + 1])
        lab = {}
        for i in range(len(xs) - 1):
            for j in range(len(ys) - 1):
                xc, yc = 0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])
                m = None
                for b in boxes:
                    if b[0] < xc < b[1] and b[2] < yc < b[3] and b[4] < zc < b[5]:
                        m = b[6]
                lab[f"c{i}_{j}"] = m
        mats.append(lab)
    while len(zs) > 2 and all(m is None for m in mats[-1].values()):
        zs, mats = zs[:-1], mats[:-1]   # no slab of void above the top
    box = ((0, 0, 0), (W, D, zs[-1]))
    return emit(case, out, lay, ("x", "y"), "z", zs, mats, box)


def top_contacts(case, lat, W, D, boxes, n):
    """n contacts on grid-aligned rectangles at the top level of a random solid box: the
    outer facets there inside the rectangle (part of a face, or of several)."""
    levels = sorted({b[5] for b in boxes if b[6] is not None})
    for c in range(n):
        z = case.R.choice(levels)
        x0, x1 = lat[0].interval(case.R.uniform(0, W * 0.6), case.R.uniform(W * 0.6, W))
        y0, y1 = lat[1].interval(case.R.uniform(0, D * 0.5), case.R.uniform(D * 0.5, D))
        case.contacts.append((f"contact{c + 1}", ((x0, y0, z), (x1, y1, z))))


def kind_layers(case, out):
    R, L, f = case.R, case.L, case.fmin
    W, D = L, L * R.uniform(0.4, 1.0)
    Zs = L * R.uniform(0.3, 0.7)
    lat = [Lattice(0, W, f), Lattice(0, D, f), Lattice(0, Zs, f)]
    boxes = [(0, W, 0, D, 0, Zs, "Silicon")]
    z = Zs
    parts = []
    for _ in range(R.randint(1, 3)):                       # stacked layers
        full = R.random() < 0.6
        x0, x1 = (0, W) if full else lat[0].interval(R.uniform(0, W * 0.4), R.uniform(W * 0.6, W))
        y0, y1 = (0, D) if full or R.random() < 0.5 else \
            lat[1].interval(R.uniform(0, D * 0.4), R.uniform(D * 0.6, D))
        z1 = lat[2].snap(z + case.thick(L * 0.15))
        if z1 <= z:
            raise Reject("layer collapsed")
        boxes.append((x0, x1, y0, y1, z, z1, R.choice(MATERIALS[1:])))
        parts.append("full layer" if full else "partial layer")
        if not full:
            break
        z = z1
    zt = max(b[5] for b in boxes)
    if R.random() < 0.6:                                   # a box on top (gate, mesa)
        x0, x1 = lat[0].interval(R.uniform(0.1 * W, 0.45 * W), R.uniform(0.55 * W, 0.9 * W))
        y0, y1 = lat[1].interval(R.uniform(0, 0.4 * D), R.uniform(0.6 * D, D))
        z1 = lat[2].snap(zt + case.thick(L * 0.3))
        if z1 <= zt:
            raise Reject("box collapsed")
        boxes.append((x0, x1, y0, y1, zt, z1, R.choice(MATERIALS)))
        parts.append("box on top")
    if R.random() < 0.6:                                   # a step (at a side) or a recess
        edge = R.random() < 0.5
        x0, x1 = lat[0].interval(0 if edge else R.uniform(0.05, 0.3) * W, R.uniform(0.2, 0.5) * W)
        y0, y1 = (0, D) if edge else lat[1].interval(R.uniform(0, 0.3) * D, R.uniform(0.6, 1) * D)
        zc = lat[2].snap(Zs - case.thick(Zs * 0.6))
        boxes.append((x0, x1, y0, y1, zc, math.inf, None))
        parts.append("step" if edge else "recess")
    case.substrate_contact = R.random() < 0.7
    top_contacts(case, lat, W, D, boxes, R.randint(0, 2))
    case.description = "silicon substrate with " + ", ".join(parts)
    return grid_emit(case, out, W, D, boxes, lat)


def kind_embedded(case, out):
    R, L, f = case.R, case.L, case.fmin
    W, D, H = L, L * R.uniform(0.5, 1.0), L * R.uniform(0.4, 0.9)
    lat = [Lattice(0, W, f), Lattice(0, D, f), Lattice(0, H, f)]
    boxes = [(0, W, 0, D, 0, H, "Silicon")]
    parts = []
    for _ in range(R.randint(1, 4)):
        where = R.choice(("inside", "well", "side", "inside"))
        w, d, h = (case.thick(W * 0.5), case.thick(D * 0.5), case.thick(H * 0.5))
        x0 = 0.0 if where == "side" else R.uniform(f, W - w - f)
        y0 = R.uniform(f, max(f, D - d - f))
        z0 = H - h if where == "well" else R.uniform(f, max(f, H - h - f))
        x0, x1 = lat[0].interval(x0, x0 + w)
        y0, y1 = lat[1].interval(y0, y0 + d)
        z0, z1 = lat[2].interval(z0, z0 + h)
        boxes.append((x0, x1, y0, y1, z0, z1, R.choice(MATERIALS)))
        parts.append(f"{where} block")
    if R.random() < 0.4:
        zc = lat[2].snap(H + case.thick(L * 0.15))
        boxes.insert(1, (0, W, 0, D, H, zc, "Oxide"))
        parts.append("cover layer")
    case.substrate_contact = R.random() < 0.5
    top_contacts(case, lat, W, D, boxes, R.randint(1, 2))
    case.description = "silicon block with " + ", ".join(parts)
    return grid_emit(case, out, W, D, boxes, lat)


# ------------------------------------------------------------------ profiles (kinds 2-4)
def offset_polyline(P, t, end_z=None):
    """The polyline P moved by t to the left of its direction (up for a left-to-right
    profile, into the trench for a trench outline); its ends stay on the vertical lines
    through P's ends, or on the line z = end_z.  Horizontal and vertical pieces stay
    exactly so (their offset coordinate is computed once), so axis-aligned faces of the
    PLC are exactly axis-aligned."""
    lines = []   # (point, direction, "h" | "v" | None)
    for (x0, y0), (x1, y1) in zip(P, P[1:]):
        dx, dy = x1 - x0, y1 - y0
        if dy == 0:
            lines.append(((x0, y0 + math.copysign(t, dx)), (dx, 0.0), "h"))
        elif dx == 0:
            lines.append(((x0 - math.copysign(t, dy), y0), (0.0, dy), "v"))
        else:
            n = math.hypot(dx, dy)
            lines.append(((x0 - t * dy / n, y0 + t * dx / n), (dx, dy), None))

    def on_line(line, x=None, y=None):
        (p, d, _) = line
        if x is not None:
            return (x, p[1] + (x - p[0]) * d[1] / d[0])
        return (p[0] + (y - p[1]) * d[0] / d[1], y)

    def meet(l1, l2):
        for a, b in ((l1, l2), (l2, l1)):
            if a[2] == "h":
                return (b[0][0], a[0][1]) if b[2] == "v" else on_line(b, y=a[0][1])
            if a[2] == "v":
                return (a[0][0], b[0][1]) if b[2] == "h" else on_line(b, x=a[0][0])
        (p, d, _), (q, e, _) = l1, l2
        a = ((q[0] - p[0]) * e[1] - (q[1] - p[1]) * e[0]) / (d[0] * e[1] - d[1] * e[0])
        return (p[0] + a * d[0], p[1] + a * d[1])

    def end(line, x):
        if end_z is None:
            return (x, line[0][1]) if line[2] == "h" else on_line(line, x=x)
        return (line[0][0], end_z) if line[2] == "v" else on_line(line, y=end_z)

    return [end(lines[0], P[0][0])] + [meet(l1, l2) for l1, l2 in zip(lines, lines[1:])] + \
        [end(lines[-1], P[-1][0])]


def segments_cross(a, b, c, d):
    def o(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    return (o(a, b, c) * o(a, b, d) < 0) and (o(c, d, a) * o(c, d, b) < 0)


def check_band(lower, upper, fmin):
    """The band between two polylines is a simple polygon at least ~fmin thick."""
    poly = lower + upper[::-1]
    n = len(poly)
    for i in range(n):
        for j in range(i + 2, n):
            if (j + 1) % n == i:
                continue
            if segments_cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]):
                raise Reject("band self-intersects")
    for p, q in zip(poly, poly[1:] + poly[:1]):
        if math.dist(p, q) < 0.5 * fmin:
            raise Reject("band edge too short")


def extrusion(case, depth, partial):
    """Breaks along the extrusion axis: the whole depth, or with a middle slab where a
    part ends inside."""
    if not partial:
        return [0.0, depth], None
    y0 = case.R.uniform(0.15, 0.35) * depth
    y1 = case.R.uniform(0.65, 0.85) * depth
    return [0.0, y0, y1, depth], 1


def profile_emit(case, out, lay, W, depth, top, breaks, mats):
    """An (x, z) layout extruded along y (or, at random, a (y, z) layout along x)."""
    swap = case.R.random() < 0.5
    plane, axis = (("y", "z"), "x") if swap else (("x", "z"), "y")
    if swap:  # the layout's u is y then, the extrusion x
        case.contacts = [(n, ((lo[1], lo[0], lo[2]), (hi[1], hi[0], hi[2])), *c) for n, (lo, hi), *c in case.contacts]
        box = ((0, 0, 0), (depth, W, top))
    else:
        box = ((0, 0, 0), (W, depth, top))
    return emit(case, out, lay, plane, axis, breaks, mats, box)


def kind_trench(case, out):
    R, L, f = case.R, case.L, case.fmin
    W = L
    Z = L * R.uniform(0.3, 0.7)
    depth = L * R.uniform(0.3, 1.0)
    ntr = R.randint(1, 2)
    slot = W / ntr
    trenches = []
    for i in range(ntr):
        wt = R.uniform(0.3, 0.6) * slot
        d = min(Z - f, case.thick(Z * 0.8) + f)
        run = 0.0 if R.random() < 0.4 else R.uniform(0.05, 0.35) * wt
        xt0 = i * slot + R.uniform(f, slot - wt - f)
        xt1 = xt0 + wt
        trenches.append([(xt0, Z), (xt0 + run, Z - d), (xt1 - run, Z - d), (xt1, Z)])
    # the gate contact covers the top from x = 0 to xc, left of the first trench
    xc = R.uniform(f, trenches[0][0][0] - f) if trenches[0][0][0] > 2 * f else None
    lay = Layout2D(L)
    si_top = [p for t in trenches for p in t]
    pad = R.random() < 0.6
    split = [(xc, Z)] if xc is not None and not pad else []
    lay.add("si", [(0, 0), (W, 0), (W, Z)] + si_top[::-1] + split + [(0, Z)])
    fill_mat = R.choice(("Oxide", "PolySilicon"))
    liner_mat = R.choice(("Oxide", "Nitride"))
    parts = []
    for i, outer in enumerate(trenches):
        wb, d = outer[2][0] - outer[1][0], Z - outer[1][1]
        tl = case.thick(min(wb, d) * 0.25)
        if R.random() < 0.5 and min(wb, d) > 4 * tl:
            inner = offset_polyline(outer, tl, end_z=Z)
            check_band(inner, outer, f)
            lay.add(f"liner{i}", outer + inner[::-1])
            lay.add(f"fill{i}", inner)
            parts.append("lined trench" + (" with sloped walls" if outer[1][0] > outer[0][0] else ""))
        else:
            lay.add(f"fill{i}", outer)
            parts.append("filled trench" + (" with sloped walls" if outer[1][0] > outer[0][0] else ""))
    top = Z
    if pad:
        top = Z + case.thick(L * 0.1)
        lay.add("pad", [(0, Z), (W, Z), (W, top)] + ([(xc, top)] if xc is not None else []) + [(0, top)])
        parts.append("pad layer")
    partial = R.random() < 0.4
    breaks, mid = extrusion(case, depth, partial)
    if partial:
        parts.append("trenches ending inside the block")
    mats = []
    for k in range(len(breaks) - 1):
        m = {}
        for c, _ in lay.cells:
            if c == "si":
                m[c] = "Silicon"
            elif c == "pad":
                m[c] = "Oxide"
            elif mid is not None and k != mid:
                m[c] = "Silicon"
            else:
                m[c] = liner_mat if c.startswith("liner") else fill_mat
        mats.append(m)
    case.substrate_contact = R.random() < 0.7
    if xc is not None:
        y0, y1 = (breaks[1], breaks[2]) if partial and R.random() < 0.5 else (0.0, depth)
        case.contacts.append(("gate", ((0, y0, top), (xc, y1, top))))
    case.description = f"silicon with {ntr} trench(es): " + ", ".join(parts)
    return profile_emit(case, out, lay, W, depth, top, breaks, mats)


def kind_steps(case, out):
    R, L, f = case.R, case.L, case.fmin
    W = L
    depth = L * R.uniform(0.3, 1.0)
    base = L * R.uniform(0.3, 0.6)
    layers = [case.thick(L * 0.08) for _ in range(R.randint(1, 2))]
    tsum = sum(layers)
    prof = [(0.0, base)]
    h = base
    for x in sorted(R.uniform(0.15, 0.85) * W for _ in range(R.randint(1, 3))):
        if x - prof[-1][0] < 3 * tsum + 2 * f:
            continue
        dh = case.thick(L * 0.2) * (1 if R.random() < 0.5 else -1)
        if h + dh < 2 * f:
            dh = -dh
        run = 0.0 if R.random() < 0.5 else R.uniform(0.2, 1.5) * abs(dh)
        prof += [(x, h), (x + run, h + dh)]
        h += dh
    if W - prof[-1][0] < 3 * tsum + 2 * f:
        raise Reject("last step too close to the side")
    prof.append((W, h))
    parts = [f"{(len(prof) - 2) // 2} step(s)" + (" with sloped walls" if any(
        p[0] != q[0] and p[1] != q[1] for p, q in zip(prof, prof[1:])) else "")]
    chains = [prof]
    planar = R.random() < 0.4
    for i, t in enumerate(layers):
        lower = chains[-1]
        if planar and i == len(layers) - 1:
            top = max(z for _, z in lower) + t
            upper = [(0.0, top), (W, top)]
            parts.append("planarizing layer")
        else:
            upper = offset_polyline(lower, t)
            parts.append("conformal layer")
        check_band(lower, upper, f)
        chains.append(upper)
    # a contact over the right part of the top's last flat piece: split it there
    last = chains[-1]
    contact = last[-1][1] == last[-2][1] and W - last[-2][0] > 2 * f
    if contact:
        xc = R.uniform(last[-2][0] + f, W - f)
        last.insert(len(last) - 1, (xc, last[-1][1]))
    lay = Layout2D(L)
    lay.add("si", [(0, 0), (W, 0)] + prof[::-1])
    mats_of = {"si": "Silicon"}
    for i, (lower, upper) in enumerate(zip(chains, chains[1:])):
        lay.add(f"l{i}", upper[::-1] + lower)
        mats_of[f"l{i}"] = R.choice(MATERIALS[1:])
    top = max(z for _, z in chains[-1])
    partial = R.random() < 0.4
    breaks, mid = extrusion(case, depth, partial)
    mats = []
    for k in range(len(breaks) - 1):
        m = dict(mats_of)
        if mid is not None and k != mid:        # the top layer ends inside the block
            m[f"l{len(layers) - 1}"] = None
        mats.append(m)
    if partial:
        parts.append("top layer ending inside")
    case.substrate_contact = R.random() < 0.7
    if contact:
        y0, y1 = (breaks[1], breaks[2]) if partial else (0.0, depth)
        case.contacts.append(("top_contact", ((xc, y0, last[-1][1]), (W, y1, last[-1][1]))))
    case.description = "stepped silicon surface with " + ", ".join(parts)
    return profile_emit(case, out, lay, W, depth, top, breaks, mats)


def prism_shape(case, a, b, z0, hmax):
    """One polygon (counter-clockwise, base on z = z0 from a to b), what it is, extra
    cells beside it, and the height above which its top is (for the gate contact)."""
    R, f = case.R, case.fmin
    w = b - a
    h = max(case.thick(hmax), 2 * f)
    shape = R.choice(("dome", "fin", "tgate", "skyline", "spacers"))
    if shape == "dome":
        r = w / 2
        n = max(2, min(16, int(math.pi * r / f)))
        arc = faceted_arc((a + b) / 2, z0 + h, r, 0, 180, n)
        return [(a, z0), (b, z0)] + arc, "dome of a faceted arc", None, z0 + h
    if shape == "fin":
        run = R.uniform(0.0, 0.3) * w
        return [(a, z0), (b, z0), (b - run, z0 + h), (a + run, z0 + h)], "fin", None, z0 + h
    if shape == "tgate" and w > 3 * f:
        ws = R.uniform(f, (w - 2 * f) / 2)
        h1 = R.uniform(f, max(f, h - f))
        return [(a + ws, z0), (b - ws, z0), (b - ws, z0 + h1), (b, z0 + h1), (b, z0 + h + f),
                (a, z0 + h + f), (a, z0 + h1), (a + ws, z0 + h1)], "T-gate (overhang)", None, z0 + h + f
    if shape == "spacers" and w > 4 * f:
        rs = R.uniform(f, w / 4)
        g0, g1 = a + rs, b - rs
        n = max(2, min(8, int(math.pi / 2 * rs / f)))
        left = [(g0 - rs * math.cos(math.radians(90 * i / n)), z0 + h - rs + rs * math.sin(math.radians(90 * i / n)))
                for i in range(1, n)]
        right = [(g1 + rs * math.cos(math.radians(90 * i / n)), z0 + h - rs + rs * math.sin(math.radians(90 * i / n)))
                 for i in range(n - 1, 0, -1)]
        if h - rs < f:
            raise Reject("spacer too tall")
        spl = [(a, z0), (g0, z0), (g0, z0 + h)] + left[::-1] + [(a, z0 + h - rs)]
        spr = [(g1, z0), (b, z0), (b, z0 + h - rs)] + right[::-1] + [(g1, z0 + h)]
        return [(g0, z0), (g1, z0), (g1, z0 + h), (g0, z0 + h)], "gate with spacers", (spl, spr), z0 + h
    # skyline: an x-monotone top of random heights (non-convex)
    n = R.randint(2, max(2, min(5, int(w / f) // 2)))
    xs = [a + w * i / n for i in range(n + 1)]
    pts = [(a, z0), (b, z0)]
    hz = None
    for i in range(n, 0, -1):
        hn = z0 + max(f, h * R.uniform(0.3, 1.0))
        hz = hn if hz is None or abs(hn - hz) >= f else hz   # no step lower than f
        pts += [(xs[i], hz), (xs[i - 1], hz)]
    clean = [pts[0]]
    for p in pts[1:]:
        if p != clean[-1]:
            clean.append(p)
    return clean, "skyline", None, max(z for _, z in clean)


def kind_prisms_on_top(case, out):
    R, L, f = case.R, case.L, case.fmin
    W = L
    depth = L * R.uniform(0.3, 1.0)
    Z = L * R.uniform(0.2, 0.5)
    lay = Layout2D(L)
    n = R.randint(1, 3)
    slot = W / n
    top_pts = []
    prisms = []
    z0 = Z
    layer = R.random() < 0.5
    if layer:
        z0 = Z + case.thick(L * 0.05)
    for i in range(n):
        w = max(3 * f, R.uniform(0.3, 0.8) * slot)
        if w > slot - 2 * f:
            raise Reject("prism does not fit")
        a = i * slot + R.uniform(f, slot - w - f)
        poly, what, extra, zc = prism_shape(case, a, a + w, z0, L * 0.4)
        prisms.append((poly, what, extra, a, a + w, zc))
        top_pts += [(a, z0), (a + w, z0)]
    # contact ends on the substrate's (or layer's) top beside the first prism
    c0 = prisms[0][3] * R.uniform(0.1, 0.4)
    contact = prisms[0][3] - c0 > f and c0 > f
    if contact:
        top_pts.insert(0, (c0, z0))
    if layer:
        lay.rect("si", 0, 0, W, Z)
        lay.add("layer", [(0, Z), (W, Z), (W, z0)] + top_pts[::-1] + [(0, z0)])
    else:
        lay.add("si", [(0, 0), (W, 0), (W, Z)] + top_pts[::-1] + [(0, Z)])
    mats_of = {"si": "Silicon", "layer": "Oxide"}
    parts = []
    for i, (poly, what, extra, a, b, _) in enumerate(prisms):
        lay.add(f"p{i}", poly)
        mats_of[f"p{i}"] = R.choice(("PolySilicon", "Oxide", "Nitride", "Silicon"))
        if extra:
            lay.add(f"sl{i}", extra[0])
            lay.add(f"sr{i}", extra[1])
            mats_of[f"sl{i}"] = mats_of[f"sr{i}"] = R.choice(("Oxide", "Nitride"))
        parts.append(what)
    partial = R.random() < 0.5
    breaks, mid = extrusion(case, depth, partial)
    mats = []
    for k in range(len(breaks) - 1):
        m = dict((c, mats_of[c]) for c, _ in lay.cells)
        if mid is not None and k != mid:
            for c, _ in lay.cells:
                if c not in ("si", "layer"):
                    m[c] = None
        mats.append(m)
    if partial:
        parts.append("ending inside the depth")
    top = max(max(z for _, z in p[0]) for p in prisms)
    y0, y1 = (breaks[1], breaks[2]) if partial else (0.0, depth)
    a, b, zc = prisms[0][3:6]
    case.contacts.append(("gate", ((a, y0, zc), (b, y1, top))))
    if contact:
        case.contacts.append(("source", ((c0, 0.0, z0), (a, depth, z0))))
    case.substrate_contact = R.random() < 0.7
    case.description = "prisms on a substrate: " + ", ".join(parts)
    return profile_emit(case, out, lay, W, depth, top, breaks, mats)


# ------------------------------------------------------------------ prisms inside (kind 5)
def star_polygon(case, cx, cy, rmax):
    """A polygon star-shaped with respect to (cx, cy), vertices in angle order."""
    R, f = case.R, case.fmin
    shape = R.choice(("circle", "rounded", "star", "L", "plus"))
    if shape == "circle":
        r = R.uniform(0.5, 1.0) * rmax
        n = max(6, min(24, int(2 * math.pi * r / f)))
        pts = faceted_arc(cx, cy, r, 0, 360, n)[:-1]
        return pts, "faceted cylinder"
    if shape == "rounded":
        hx, hy = R.uniform(0.5, 1.0) * rmax * 0.7, R.uniform(0.5, 1.0) * rmax * 0.7
        rr = R.uniform(0.25, 0.9) * min(hx, hy)
        n = max(1, min(6, int(math.pi / 2 * rr / f)))
        pts = []
        for qx, qy, a0 in ((1, 1, 0), (-1, 1, 90), (-1, -1, 180), (1, -1, 270)):
            pts += faceted_arc(cx + qx * (hx - rr), cy + qy * (hy - rr), rr, a0, a0 + 90, n)
        return pts, "rounded block"
    if shape == "star":
        n = R.randint(5, 9)
        pts = []
        for i in range(2 * n):
            a = math.pi * i / n
            r = rmax * (R.uniform(0.75, 1.0) if i % 2 == 0 else R.uniform(0.35, 0.6))
            pts.append((cx + r * math.cos(a), cy + r * math.sin(a)))
        return pts, "star prism"
    a, b = R.uniform(0.25, 0.45) * rmax, rmax * R.uniform(0.8, 1.0)
    if shape == "L":   # corner square [-a, a]^2 around the centre, legs along +x and +y
        pts = [(-a, -a), (b, -a), (b, a), (a, a), (a, b), (-a, b)]
        return [(cx + x, cy + y) for x, y in pts], "L prism"
    pts = [(a, -a), (b, -a), (b, a), (a, a), (a, b), (-a, b), (-a, a), (-b, a), (-b, -a), (-a, -a),
           (-a, -b), (a, -b)]
    return [(cx + x, cy + y) for x, y in pts], "plus prism"


def ray_to_box(c, v, box):
    """Where the ray from c through v leaves the rectangle box = (x0, y0, x1, y1)."""
    dx, dy = v[0] - c[0], v[1] - c[1]
    best = None
    for t, fix in ((((box[0] if dx < 0 else box[2]) - c[0]) / dx if dx else math.inf, "x"),
                   (((box[1] if dy < 0 else box[3]) - c[1]) / dy if dy else math.inf, "y")):
        if best is None or t < best[0]:
            best = (t, fix)
    t, fix = best
    if fix == "x":
        return (box[0] if dx < 0 else box[2], c[1] + t * dy)
    return (c[0] + t * dx, box[1] if dy < 0 else box[3])


def ring_cells(lay, name, c, poly, box, f):
    """Split the rectangle minus a star-shaped polygon into simple cells by rays from its
    centre through four vertices, one toward each corner of the rectangle."""
    corners = [(box[2], box[3]), (box[0], box[3]), (box[0], box[1]), (box[2], box[1])]
    ang = [math.atan2(p[1] - c[1], p[0] - c[0]) for p in poly]
    chosen = []
    for q in corners:
        aq = math.atan2(q[1] - c[1], q[0] - c[0])
        i = min(range(len(poly)), key=lambda j: abs(math.remainder(ang[j] - aq, 2 * math.pi)))
        if i in chosen:
            raise Reject("rays coincide")
        chosen.append(i)
    hits = [ray_to_box(c, poly[i], box) for i in chosen]
    for i, h in zip(chosen, hits):
        if math.dist(poly[i], h) < f:
            raise Reject("polygon too close to the box")
        for cq in corners:
            if 0 < math.dist(h, cq) < f:
                raise Reject("ray too close to a corner")
    order = sorted(range(4), key=lambda m: ang[chosen[m]] % (2 * math.pi))
    for m in range(4):
        i, j = chosen[order[m]], chosen[order[(m + 1) % 4]]
        hi, hj = hits[order[m]], hits[order[(m + 1) % 4]]
        ai = math.atan2(hi[1] - c[1], hi[0] - c[0]) % (2 * math.pi)
        aj = math.atan2(hj[1] - c[1], hj[0] - c[0]) % (2 * math.pi)
        if aj <= ai:
            aj += 2 * math.pi
        mid = []
        for q in corners:
            aq = math.atan2(q[1] - c[1], q[0] - c[0]) % (2 * math.pi)
            if aq < ai:
                aq += 2 * math.pi
            if ai < aq < aj:
                mid.append((aq, q))
        chain = []
        p = i
        while True:
            chain.append(poly[p])
            if p == j:
                break
            p = (p + 1) % len(poly)
        lay.add(f"{name}{m}", [hi] + [q for _, q in sorted(mid)] + [hj] + chain[::-1])


def kind_prisms_inside(case, out):
    R, L, f = case.R, case.L, case.fmin
    W, D = L, L * R.uniform(0.5, 1.0)
    two = W > 2 * D * 0.9 and R.random() < 0.7 or R.random() < 0.3
    lay = Layout2D(L)
    parts = []
    prism_cells = []
    halves = [(0, 0, W / 2, D), (W / 2, 0, W, D)] if two else [(0, 0, W, D)]
    for h, box in enumerate(halves):
        bw, bd = box[2] - box[0], box[3] - box[1]
        c = (box[0] + bw * R.uniform(0.4, 0.6), box[1] + bd * R.uniform(0.4, 0.6))
        rmax = min(c[0] - box[0], box[2] - c[0], c[1] - box[1], box[3] - c[1]) - f
        if rmax < 3 * f:
            raise Reject("no room for a prism")
        poly, what = star_polygon(case, c[0], c[1], rmax)
        for p, q in zip(poly, poly[1:] + poly[:1]):
            if math.dist(p, q) < 0.5 * f:
                raise Reject("polygon edge too short")
        lay.add(f"prism{h}", poly)
        ring_cells(lay, f"ring{h}_", c, poly, box, f)
        prism_cells.append(f"prism{h}")
        parts.append(what)
    # slabs: substrate, optional cover layer; each prism through some of them
    H = L * R.uniform(0.4, 0.8)
    zs = [0.0]
    zb0 = R.uniform(0.1, 0.4) * H
    zb1 = R.uniform(0.6, 0.9) * H
    zs += [zb0, zb1, H]
    layer = R.random() < 0.5
    if layer:
        zs.append(H + case.thick(L * 0.15))
        parts.append("cover layer")
    mats = []
    prism_mat = {p: R.choice(MATERIALS[1:]) for p in prism_cells}
    span = {p: R.choice(((1, 2), (1, 3), (2, 3), (1, len(zs) - 1))) for p in prism_cells}
    for k in range(len(zs) - 1):
        m = {}
        for cn, _ in lay.cells:
            base = "Oxide" if layer and k == len(zs) - 2 else "Silicon"
            p = cn if cn in prism_mat else None
            m[cn] = prism_mat[p] if p and span[p][0] <= k < span[p][1] else base
        mats.append(m)
    top = zs[-1]
    case.substrate_contact = R.random() < 0.6
    x0, x1 = 0.0, W * R.uniform(0.2, 0.5)
    # a contact over part of the top: the top face is split along the prism's outline and
    # the rays of its ring cells
    p0 = prism_cells[0]
    if span[p0][1] == len(zs) - 1:   # the prism's own top face (a plug through the layers)
        case.contacts.append(("plug", ((0, 0, top), (W, D, top)), {p0}))
    else:
        case.contacts.append(("top_contact", ((x0, 0, top), (x1, D, top))))
    case.description = "layered block with embedded " + ", ".join(parts)
    box = ((0, 0, 0), (W, D, top))
    return emit(case, out, lay, ("x", "y"), "z", zs, mats, box)


KINDS = [("layers", kind_layers), ("embedded", kind_embedded), ("trenches", kind_trench),
         ("steps", kind_steps), ("prisms on top", kind_prisms_on_top),
         ("prisms inside", kind_prisms_inside)]


def generate(out, k):
    name, fn = KINDS[k % len(KINDS)]
    R = random.Random(2000003 * k + 29)
    for attempt in range(200):
        case = Case(k, R, name)
        try:
            return fn(case, out)
        except (Reject, ZeroDivisionError) as e:  # a degenerate draw (parallel offset lines)
            last = e
            continue
    raise SystemExit(f"gen-{k}: no valid {name} geometry in 200 draws (last: {last})")


def generate_and_check(job):
    """Case k written (and checked): None, or the one-line reason it is not valid."""
    out, k, check = job
    name = generate(out, k)
    if not check:
        return None
    from geomcheck3d import Fail, check_file
    with open(os.path.join(out, name + ".volumes.json")) as fh:
        expect = json.load(fh)
    try:
        check_file(os.path.join(out, name + ".poly"), expect)
    except (Fail, ValueError) as e:
        return f"FAIL {name}: geometry: {e}"
    return None


def main(argv):
    args, check, jobs = [], False, 1
    it = iter(argv[1:])
    for a in it:
        if a == "--check":
            check = True
        elif a == "--jobs":
            jobs = int(next(it))
        else:
            args.append(a)
    if len(args) != 3:
        sys.exit(__doc__)
    out, first, count = args[0], int(args[1]), int(args[2])
    os.makedirs(out, exist_ok=True)
    work = [(out, k, check) for k in range(first, first + count)]
    if jobs > 1:
        import multiprocessing
        with multiprocessing.Pool(jobs) as pool:
            res = pool.map(generate_and_check, work, chunksize=4)
    else:
        res = [generate_and_check(w) for w in work]
    bad = [r for r in res if r]
    for r in bad:
        print(r)
    if bad:
        sys.exit(1)


if __name__ == "__main__":
    main(sys.argv)
