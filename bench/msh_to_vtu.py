#!/usr/bin/python3
"""Gmsh .msh -> VTU for the benchmarks: linear tets only, unused nodes dropped, every tet
oriented positively (ptet's convention: det[b-a, c-a, d-a] > 0), and the analytic point field
    p = sin(3x) cos(2y) + tanh(10 (x - 2)).
Uses meshio (Debian's python3-meshio, installed for /usr/bin/python3).

usage: msh_to_vtu.py IN.msh OUT.vtu
"""
import sys

import meshio
import numpy as np


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    mesh = meshio.read(sys.argv[1])
    tets = np.concatenate([c.data for c in mesh.cells if c.type == "tetra"]).astype(np.int64)
    if tets.size == 0:
        sys.exit(f"{sys.argv[1]}: expected linear tetrahedra, found none")
    points = np.asarray(mesh.points, dtype=np.float64)

    # Drop nodes no tet uses, keeping the order of the rest.
    used = np.zeros(len(points), dtype=bool)
    used[tets.ravel()] = True
    new_id = np.cumsum(used) - 1
    points = points[used]
    tets = new_id[tets]

    a, b, c, d = (points[tets[:, i]] for i in range(4))
    det = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)
    if np.any(det == 0):
        sys.exit(f"{sys.argv[1]}: {int(np.sum(det == 0))} flat tets")
    flip = det < 0
    tets[flip, 2], tets[flip, 3] = tets[flip, 3].copy(), tets[flip, 2].copy()

    x, y = points[:, 0], points[:, 1]
    p = np.sin(3 * x) * np.cos(2 * y) + np.tanh(10 * (x - 2))
    out = meshio.Mesh(points, [("tetra", tets)], point_data={"p": p})
    meshio.write(sys.argv[2], out, binary=True, compression="zlib")
    print(f"{sys.argv[2]}: {len(points)} points, {len(tets)} tets ({int(flip.sum())} reoriented)")


if __name__ == "__main__":
    main()
