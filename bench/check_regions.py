#!/usr/bin/python3
"""Whether a level of bench/blade_regions.geo's mesh keeps its three regions apart.

A tet of a plug (gmsh:physical 2 or 3) must have every corner within the plug's cylinder
(radius 0.4 about x = 1 or 3, y = 1), a tet of the slab (1) every corner outside both, to a
millionth of the radius (Gmsh puts the walls' vertices on the cylinders). Prints the tets that
break this, each region's volume, and `ptet check` of each region as a mesh of its own.
Uses meshio (Debian's python3-meshio, installed for /usr/bin/python3).

usage: check_regions.py MESH PTET
"""
import os
import subprocess
import sys
import tempfile

import meshio
import numpy as np

RADIUS = 0.4


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    mesh = meshio.read(sys.argv[1])
    tets = np.concatenate([c.data for c in mesh.cells if c.type == "tetra"])
    groups = np.concatenate([d for c, d in zip(mesh.cells, mesh.cell_data["gmsh:physical"]) if c.type == "tetra"]).ravel()
    corners = mesh.points[tets]
    left = np.hypot(corners[..., 0] - 1, corners[..., 1] - 1)
    right = np.hypot(corners[..., 0] - 3, corners[..., 1] - 1)
    slack = RADIUS * 1e-6
    outside = ((groups == 2) & (left.max(1) > RADIUS + slack)) | ((groups == 3) & (right.max(1) > RADIUS + slack)) | (
        (groups == 1) & ((left.min(1) < RADIUS - slack) | (right.min(1) < RADIUS - slack)))
    a, b, c, d = (corners[:, i] for i in range(4))
    volumes = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6
    print("%s: %d tets, %d outside their region; volumes %s" % (
        sys.argv[1], len(tets), outside.sum(), ", ".join("%d: %.6f" % (g, volumes[groups == g].sum()) for g in (1, 2, 3))))
    with tempfile.TemporaryDirectory() as scratch:
        for g in (1, 2, 3):
            part = tets[groups == g]
            used = np.unique(part)
            renumber = np.full(len(mesh.points), -1)
            renumber[used] = np.arange(len(used))
            path = os.path.join(scratch, "region%d.vtu" % g)
            meshio.write(path, meshio.Mesh(mesh.points[used], [("tetra", renumber[part])]))
            check = subprocess.run([sys.argv[2], "check", path], capture_output=True, text=True)
            print("  region %d alone: %s" % (g, check.stdout.strip().splitlines()[-1]))


if __name__ == "__main__":
    main()
