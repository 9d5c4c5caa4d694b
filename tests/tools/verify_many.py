#!/usr/bin/python3
"""Runs the independent checker (../shared/tools/verify/verify.py) on many meshes in one
process, so randomized suites do not pay Python's and SciPy's start-up per case.

usage: verify_many.py [--skip-delaunay] MESH...      (or the mesh paths on stdin)
prints one line per mesh: "<exit> <path> <verify.py --summary-line>", where exit is what
verify.py would return (0 BMCDT, 1 not, 2 unreadable); exits 1 if any mesh is not 0.
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
shared = os.environ.get("NOF_SHARED_DIR", os.path.join(here, "..", "..", "..", "shared"))
sys.path.insert(0, os.path.join(shared, "tools", "verify"))
import verify as V  # noqa: E402  (the independent checker, imported once)
from bmcdt_verify.readers import MeshReadError  # noqa: E402


def main(argv):
    skip_delaunay = "--skip-delaunay" in argv
    paths = [a for a in argv if not a.startswith("--")] or [l.strip() for l in sys.stdin if l.strip()]
    opts = {"skip_delaunay": skip_delaunay, "skip_conformity": False, "skip_box": False,
            "skip_quality": False, "dim": None, "region_key": None, "pslg": None, "workers": 2}
    worst = 0
    for p in paths:
        try:
            R = V.verify(p, opts)
            rc = 0 if R["bmcdt"] else 1
            line = V.summary_line(R)
        except (MeshReadError, OSError, ValueError, KeyError, IndexError) as e:
            rc, line = 2, f"unreadable input: {type(e).__name__}: {e}"
        print(f"{rc} {p} {line}", flush=True)
        worst = max(worst, rc)
    return 1 if worst else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
