#!/usr/bin/python3
"""Whether a level keeps a tagged surface inside the domain (physical surface 12) in place.

shell: tests/data/gmsh/inner_shell.geo's mesh, the surface the inner box [0.3, 0.7]^3 (an
interface of two pieces of one region). Every corner of its triangles must lie on that box's
surface, their area must be the box's (0.96), and no tet may have a corner strictly inside the
box and one strictly outside.
plate: tests/data/gmsh/baffle.geo's mesh, the surface the plate x = 0.5, y and z in [0.25, 0.75]
(a baffle). Every corner must lie on the plate, their area must be the plate's (0.25), and no tet
may have a corner on each side of x = 0.5 whose segment meets the plate's inside.
All to 1e-12. Prints the tets, the surface's triangles, vertices and area, and the counts of
corners off the surface and of tets across it.
Uses meshio (Debian's python3-meshio, installed for /usr/bin/python3).

usage: check_inner_surfaces.py shell|plate MESH.msh...
"""
import sys

import meshio
import numpy as np

EPS = 1e-12


def inside_box(x, low, high, margin):
    return np.all((x > low + margin) & (x < high - margin), axis=-1)


def shell(points, tets, corners):
    area = 0.96
    off = inside_box(corners, 0.3, 0.7, EPS) | ~inside_box(corners, 0.3, 0.7, -EPS)
    inside, outside = inside_box(points, 0.3, 0.7, EPS), ~inside_box(points, 0.3, 0.7, -EPS)
    across = np.any(inside[tets], axis=1) & np.any(outside[tets], axis=1)
    return area, np.count_nonzero(off), np.count_nonzero(across)


def plate(points, tets, corners):
    area = 0.25
    yz = corners[:, 1:]
    off = (np.abs(corners[:, 0] - 0.5) > EPS) | np.any((yz < 0.25 - EPS) | (yz > 0.75 + EPS), axis=1)
    # A tet edge from x < 0.5 to x > 0.5 that meets the plane inside the plate (away from its rim).
    across = np.zeros(len(tets), dtype=bool)
    for i in range(4):
        for j in range(i + 1, 4):
            p, q = points[tets[:, i]], points[tets[:, j]]
            crosses = (p[:, 0] - 0.5) * (q[:, 0] - 0.5) < -EPS
            t = np.where(crosses, (0.5 - p[:, 0]) / np.where(crosses, q[:, 0] - p[:, 0], 1), 0)
            hit = p[:, 1:] + t[:, None] * (q[:, 1:] - p[:, 1:])
            across |= crosses & np.all((hit > 0.25 + EPS) & (hit < 0.75 - EPS), axis=1)
    return area, np.count_nonzero(off), np.count_nonzero(across)


def main():
    if len(sys.argv) < 3 or sys.argv[1] not in ("shell", "plate"):
        sys.exit(__doc__)
    measure = shell if sys.argv[1] == "shell" else plate
    for name in sys.argv[2:]:
        mesh = meshio.read(name)
        points, tets = mesh.points, mesh.cells_dict["tetra"]
        triangles = np.vstack([c.data[tags == 12] for c, tags in zip(mesh.cells, mesh.cell_data["gmsh:physical"]) if c.type == "triangle"])
        corners = points[triangles]
        area = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1).sum()
        expected, off, across = measure(points, tets, points[triangles.ravel()])
        print(f"{name}: {len(tets)} tets; surface {len(triangles)} triangles, {len(np.unique(triangles))} vertices, "
              f"area {area:.12f} ({expected}); {off} corners off it, {across} tets across it")


if __name__ == "__main__":
    main()
