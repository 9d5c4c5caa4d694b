#!/usr/bin/python3
"""Randomized device-like 2D geometries for the end-to-end suite (tests/e2e/2d-random.sh).

usage: /usr/bin/python3 2d-random-geometry.py OUTDIR FIRST COUNT

Writes gen-<k>.poly + gen-<k>.json for k = FIRST .. FIRST+COUNT-1; geometry k depends only
on k (seeded by it), so a failing case is reproduced by its number alone.  The shapes are
built with the shared generator's Geometry/Path classes (interfaces shared by construction):

  k % 5 == 0  planar stack: silicon / oxide / poly, full width or a gate over part of it
  k % 5 == 1  trench with a round bottom, lined with oxide and filled with poly
  k % 5 == 2  LOCOS-like tanh bird's beak between silicon and oxide
  k % 5 == 3  thin oxide on a shallow arc, faces sampled differently (fronts collide)
  k % 5 == 4  rectangles: a buried oxide block and a nitride cap with right-angle corners

Sizes, segment counts, hloc, factor, maxlevel, hglob and maxedgelength are random.
"""
import math
import os
import random
import sys

# the shared generators live beside the checkout: <repo>/../shared/tools/geometry
_here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("NOF_SHARED_GEOMETRY_TOOLS",
                                  os.path.join(_here, "..", "..", "..", "shared", "tools", "geometry")))
from geomgen2d import Geometry, Path, arc, front, glob, grid_only, mel  # noqa: E402


def planar(k, R):
    g = Geometry(f"gen-{k}", "random planar stack")
    for b, kind in [("si_ox", "interface"), ("ox_poly", "interface"), ("bottom", "contact"),
                    ("gate", "contact"), ("sides", "artificial"), ("surface", "artificial")]:
        g.boundary(b, kind)
    W, D = R.uniform(1, 4), R.uniform(0.5, 3)
    tox, tpo = R.uniform(0.01, 0.1), R.uniform(0.1, 0.4)
    full = R.random() < 0.5
    x0, x1 = (0.0, W) if full else (W * R.uniform(0.1, 0.35), W * R.uniform(0.65, 0.9))
    si_ox = Path([(x1, 0), (x0, 0)], "si_ox")
    ox_po = Path([(x1, tox), (x0, tox)], "ox_poly")
    outer = [Path([(0, -D), (W, -D)], "bottom"), Path([(W, -D), (W, 0)], "sides")]
    if not full:
        outer.append(Path([(W, 0), (x1, 0)], "surface"))
    outer.append(si_ox)
    if not full:
        outer.append(Path([(x0, 0), (0, 0)], "surface"))
    outer.append(Path([(0, 0), (0, -D)], "sides"))
    g.region("silicon", "Silicon", (W / 2, -D / 2), outer)
    side_r = "sides" if full else "surface"
    g.region("oxide", "Oxide", ((x0 + x1) / 2, tox / 2), [
        si_ox.rev(), Path([(x1, 0), (x1, tox)], side_r), ox_po, Path([(x0, tox), (x0, 0)], side_r)])
    g.region("poly", "PolySilicon", ((x0 + x1) / 2, tox + tpo / 2), [
        ox_po.rev(), Path([(x1, tox), (x1, tox + tpo)], side_r),
        Path([(x1, tox + tpo), (x0, tox + tpo)], "gate"), Path([(x0, tox + tpo), (x0, tox)], side_r)])
    hg = R.uniform(0.03, 0.15)
    g.suggested = {
        "global": glob(0.05, 1.3, 20, R.uniform(0.2, 0.5)),
        "interfaces": [front("si_ox", R.uniform(0.001, 0.01), R.uniform(1.2, 1.6), R.randint(6, 20),
                             hg, ["silicon"] + (["poly"] if R.random() < 0.3 else [])),
                       grid_only("ox_poly", hg)],
        "regions": mel(silicon=R.uniform(0.2, 0.6), oxide=max(tox, 0.03), poly=R.uniform(0.05, 0.2)),
    }
    return g


def trench(k, R):
    g = Geometry(f"gen-{k}", "random trench with a round bottom")
    for b, kind in [("si_ox", "interface"), ("ox_poly", "interface"), ("top", "contact"),
                    ("gate", "contact"), ("bottom", "contact"), ("sides", "artificial"),
                    ("cap", "artificial")]:
        g.boundary(b, kind)
    W, wt, depth = R.uniform(2, 5), R.uniform(0.4, 1.2), R.uniform(1.0, 4.0)
    H = depth + R.uniform(2, 10)
    tox = R.uniform(0.03, 0.12) * wt
    n = R.randint(12, 40)
    xl, xr = W / 2 - wt / 2, W / 2 + wt / 2
    xc, r, yarc = W / 2, wt / 2, -depth
    t_si = Path([(xr, 0)] + arc(xc, yarc, r, 0.0, -math.pi, n) + [(xl, 0)], "si_ox")
    t_po = Path([(xr - tox, 0)] + arc(xc, yarc, r - tox, 0.0, -math.pi, n) + [(xl + tox, 0)], "ox_poly")
    g.region("silicon", "Silicon", (W * 0.1, -H / 2), [
        Path([(0, -H), (W, -H)], "bottom"), Path([(W, -H), (W, 0)], "sides"),
        Path([(W, 0), (xr, 0)], "top"), t_si, Path([(xl, 0), (0, 0)], "top"),
        Path([(0, 0), (0, -H)], "sides")])
    g.region("oxide", "Oxide", (xl + tox / 2, -depth / 2), [
        t_si.rev(), Path([(xr, 0), (xr - tox, 0)], "cap"), t_po, Path([(xl + tox, 0), (xl, 0)], "cap")])
    g.region("poly", "PolySilicon", (xc, -depth / 2), [t_po.rev(), Path([(xr - tox, 0), (xl + tox, 0)], "gate")])
    hg = R.uniform(0.04, 0.15)
    g.suggested = {
        "global": glob(0.1, 1.3, 25, R.uniform(0.5, 2.0)),
        "interfaces": [front("si_ox", R.uniform(0.002, 0.02), R.uniform(1.2, 1.6), R.randint(6, 20),
                             hg, ["silicon"]),
                       grid_only("ox_poly", hg)],
        "regions": mel(silicon=R.uniform(0.5, 2.0), oxide=max(tox, 0.05), poly=R.uniform(0.1, 0.3)),
    }
    return g


def locos(k, R):
    g = Geometry(f"gen-{k}", "random LOCOS-like bird's beak")
    for b, kind in [("si_ox", "interface"), ("bottom", "contact"), ("sides", "artificial"),
                    ("ambient", "artificial")]:
        g.boundary(b, kind)
    W, D = R.uniform(2, 5), R.uniform(1, 3)
    x0, w = W * R.uniform(0.3, 0.6), R.uniform(0.15, 0.5)
    tpad, tfield, below = R.uniform(0.02, 0.06), R.uniform(0.2, 0.6), R.uniform(0.3, 0.5)

    def s(x):
        return 0.5 * (1.0 - math.tanh((x - x0) / w))
    s0, s1 = s(0.0), s(W)

    def sn(x):
        return (s(x) - s1) / (s0 - s1)
    n = R.randint(15, 45)
    xs = sorted(set([0.0, W] + [round(W * (i + R.uniform(0.2, 0.8)) / n, 12) for i in range(n)]))
    ib = Path([(x, -below * tfield * sn(x)) for x in reversed(xs)], "si_ox")
    top = Path([(x, tpad + (tfield * (1 - below) - tpad) * sn(x)) for x in reversed(xs)], "ambient")
    g.region("silicon", "Silicon", (W / 2, -D + 0.1), [
        Path([(0, -D), (W, -D)], "bottom"), Path([(W, -D), ib.points[0]], "sides"), ib,
        Path([ib.points[-1], (0, -D)], "sides")])
    g.region("oxide", "Oxide", (xs[1] / 2, 0.0), [
        ib.rev(), Path([ib.points[0], top.points[0]], "sides"), top,
        Path([top.points[-1], ib.points[-1]], "sides")])
    hg = R.uniform(0.03, 0.1)
    sides = ["silicon"] + (["oxide"] if R.random() < 0.5 else [])
    g.suggested = {
        "global": glob(0.05, 1.3, 20, R.uniform(0.1, 0.3)),
        "interfaces": [front("si_ox", R.uniform(0.001, 0.006), R.uniform(1.2, 1.6), R.randint(5, 15), hg, sides)],
        "regions": mel(silicon=R.uniform(0.15, 0.4), oxide=R.uniform(0.04, 0.1)),
    }
    return g


def height_at(poly, x):
    """y of the polyline (x decreasing along it) at x."""
    for (x0, y0), (x1, y1) in zip(poly, poly[1:]):
        if x1 <= x <= x0:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    raise ValueError("x outside the polyline")


def thin(k, R):
    g = Geometry(f"gen-{k}", "random thin oxide on a shallow arc")
    for b, kind in [("si_ox", "interface"), ("ox_poly", "interface"), ("bottom", "contact"),
                    ("gate", "contact"), ("sides", "artificial")]:
        g.boundary(b, kind)
    W, D, T = R.uniform(1, 3), R.uniform(0.3, 1.0), R.uniform(0.2, 0.6)
    tox = R.uniform(0.003, 0.02)
    rise = R.uniform(0.0, 0.15)
    n1, n2 = R.randint(10, 40), R.randint(10, 40)
    if rise > 0.01:
        Rr = (W * W / 4 + rise * rise) / (2 * rise)
        yc, half = rise - Rr, math.asin(W / 2 / Rr)
        lo = arc(W / 2, yc, Rr, math.pi / 2 - half, math.pi / 2 + half, n1)
        up = arc(W / 2, yc, Rr + tox, math.pi / 2 - math.asin(W / 2 / (Rr + tox)),
                 math.pi / 2 + math.asin(W / 2 / (Rr + tox)), n2)
    else:
        lo = [(W * (1 - i / n1), 0.0) for i in range(n1 + 1)]
        up = [(W * (1 - i / n2), tox) for i in range(n2 + 1)]
    si_ox, ox_po = Path(lo, "si_ox"), Path(up, "ox_poly")
    g.region("silicon", "Silicon", (W / 2, -D / 2), [
        Path([(0, -D), (W, -D)], "bottom"), Path([(W, -D), lo[0]], "sides"), si_ox,
        Path([lo[-1], (0, -D)], "sides")])
    ytop = max(p[1] for p in up) + T
    g.region("oxide", "Oxide", (W / 2, (height_at(lo, W / 2) + height_at(up, W / 2)) / 2), [
        si_ox.rev(), Path([lo[0], up[0]], "sides"), ox_po, Path([up[-1], lo[-1]], "sides")])
    g.region("poly", "PolySilicon", (W / 2, ytop - T / 4), [
        ox_po.rev(), Path([up[0], (W, ytop)], "sides"), Path([(W, ytop), (0, ytop)], "gate"),
        Path([(0, ytop), up[-1]], "sides")])
    hg = R.uniform(0.03, 0.1)
    g.suggested = {
        "global": glob(0.05, 1.3, 20, R.uniform(0.1, 0.3)),
        "interfaces": [front("si_ox", R.uniform(0.0005, 0.004), R.uniform(1.2, 1.6), R.randint(5, 15), hg, ["silicon"]),
                       front("ox_poly", R.uniform(0.001, 0.006), R.uniform(1.2, 1.6), R.randint(4, 12), hg, ["poly"])],
        "regions": mel(silicon=R.uniform(0.1, 0.3), oxide=0.05, poly=R.uniform(0.05, 0.2)),
    }
    return g


def blocks(k, R):
    g = Geometry(f"gen-{k}", "random buried oxide block and nitride cap")
    for b, kind in [("si_box", "interface"), ("si_nit", "interface"), ("bottom", "contact"),
                    ("sides", "artificial"), ("surface", "artificial")]:
        g.boundary(b, kind)
    W, D = R.uniform(1.5, 4), R.uniform(1, 3)
    bx0, bx1 = W * R.uniform(0.1, 0.3), W * R.uniform(0.35, 0.5)
    by = -D * R.uniform(0.2, 0.5)
    nx0, nx1 = W * R.uniform(0.55, 0.7), W * R.uniform(0.75, 0.95)
    tn = R.uniform(0.05, 0.3)
    box = Path([(bx0, 0), (bx0, by), (bx1, by), (bx1, 0)], "si_box")
    nit = Path([(nx1, 0), (nx0, 0)], "si_nit")
    g.region("silicon", "Silicon", (W * 0.52, -D / 2), [
        Path([(0, -D), (W, -D)], "bottom"), Path([(W, -D), (W, 0)], "sides"),
        Path([(W, 0), (nx1, 0)], "surface"), nit, Path([(nx0, 0), (bx1, 0)], "surface"),
        box.rev(), Path([(bx0, 0), (0, 0)], "surface"), Path([(0, 0), (0, -D)], "sides")])
    g.region("buried_oxide", "Oxide", ((bx0 + bx1) / 2, by / 2), [box, Path([(bx1, 0), (bx0, 0)], "surface")])
    g.region("cap", "Nitride", ((nx0 + nx1) / 2, tn / 2), [
        nit.rev(), Path([(nx1, 0), (nx1, tn), (nx0, tn), (nx0, 0)], "surface")])
    hg = R.uniform(0.03, 0.12)
    g.suggested = {
        "global": glob(0.05, 1.3, 20, R.uniform(0.15, 0.4)),
        "interfaces": [front("si_box", R.uniform(0.001, 0.01), R.uniform(1.2, 1.6), R.randint(5, 15), hg,
                             ["silicon"] + (["buried_oxide"] if R.random() < 0.4 else [])),
                       front("si_nit", R.uniform(0.001, 0.01), R.uniform(1.2, 1.6), R.randint(5, 15), hg, ["silicon"])],
        "regions": mel(silicon=R.uniform(0.15, 0.5), buried_oxide=R.uniform(0.05, 0.2), cap=R.uniform(0.03, 0.1)),
    }
    return g


KINDS = [planar, trench, locos, thin, blocks]


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    out, first, count = argv[1], int(argv[2]), int(argv[3])
    os.makedirs(out, exist_ok=True)
    for k in range(first, first + count):
        R = random.Random(1000003 * k + 17)
        KINDS[k % len(KINDS)](k, R).write(out)


if __name__ == "__main__":
    main(sys.argv)
