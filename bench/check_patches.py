#!/usr/bin/python3
"""Whether a level of bench/blade_patches.geo's mesh keeps its boundary patches in place.

Each tagged triangle must lie on its patch's surface: inlet on x = 0, outlet on x = 4, top left
on z = 1 with x <= 2 and top right with x >= 2 (the two meet on a flat face), holes on the two
cylinders (radius 0.4 about x = 1 or 3, y = 1, to a millionth of the radius: Gmsh puts their
vertices on them), walls on z = 0, y = 0 or y = 2. Prints the count of each patch and of the
triangles out of place, and whether the triangles are the boundary of the tets, each face once.
Uses meshio (Debian's python3-meshio, installed for /usr/bin/python3).

usage: check_patches.py MESH.msh
"""
import sys

import meshio
import numpy as np

RADIUS = 0.4
NAMES = {11: "inlet", 12: "outlet", 13: "top left", 14: "top right", 15: "holes", 16: "walls"}


def boundary_faces(tets):
    faces = np.sort(np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 2, 3]], tets[:, [0, 1, 3]], tets[:, [0, 1, 2]]]), axis=1)
    unique, count = np.unique(faces, axis=0, return_counts=True)
    return unique[count == 1]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    mesh = meshio.read(sys.argv[1])
    tets = np.concatenate([c.data for c in mesh.cells if c.type == "tetra"])
    triangles = np.concatenate([c.data for c in mesh.cells if c.type == "triangle"])
    tags = np.concatenate([d for c, d in zip(mesh.cells, mesh.cell_data["gmsh:physical"]) if c.type == "triangle"]).ravel()
    p = mesh.points[triangles]
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    on_hole = (np.abs(np.hypot(x - 1, y - 1) - RADIUS) <= RADIUS * 1e-6) | (np.abs(np.hypot(x - 3, y - 1) - RADIUS) <= RADIUS * 1e-6)
    in_place = {
        11: (x == 0).all(1),
        12: (x == 4).all(1),
        13: ((z == 1) & (x <= 2)).all(1),
        14: ((z == 1) & (x >= 2)).all(1),
        15: on_hole.all(1),
        16: (z == 0).all(1) | (y == 0).all(1) | (y == 2).all(1),
    }
    ok = np.zeros(len(tags), dtype=bool)
    for tag, where in in_place.items():
        ok |= (tags == tag) & where
    counts = ", ".join("%s %d" % (NAMES[t], (tags == t).sum()) for t in sorted(NAMES))
    boundary = boundary_faces(tets)
    tagged = np.unique(np.sort(triangles, axis=1), axis=0)
    is_boundary = len(tagged) == len(triangles) and np.array_equal(tagged, boundary)
    print("%s: %d tets, %d tagged triangles (%s), %d out of place; the boundary each once: %s" % (
        sys.argv[1], len(tets), len(tags), counts, (~ok).sum(), "yes" if is_boundary else "no"))


if __name__ == "__main__":
    main()
