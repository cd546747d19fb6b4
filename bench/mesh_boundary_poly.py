#!/usr/bin/python3
"""Writes the boundary of a quad mesh as a Triangle .poly, for the Gmsh comparison.

  mesh_boundary_poly.py MESH.msh OUT.poly

paraquad's mesh boundary is exactly its prepared boundary (SPEC §2): where paraquad
resampled the input (the Gulf of Mexico at h = 2 km), Gmsh must get that boundary, not the
input's, to mesh the same region at the same size. Boundary edges are the quad edges used
by one quad; they are chained into rings, the ring of largest area first (the outer one).
"""
import sys

import meshio
import numpy as np
from poly_rings import chain_rings


def main():
    mesh = meshio.read(sys.argv[1])
    quads = np.vstack([c.data for c in mesh.cells if c.type == "quad"])
    edges = np.concatenate([quads[:, [i, (i + 1) % 4]] for i in range(4)])
    key = np.sort(edges, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = edges[counts[inverse.ravel()] == 1]
    nxt = {int(a): int(b) for a, b in boundary}
    if len(nxt) != len(boundary):
        sys.exit(f"{sys.argv[1]}: a boundary vertex has two outgoing boundary edges")
    pts = mesh.points[:, :2]
    rings = chain_rings(nxt)

    def area(r):
        x, y = pts[r, 0], pts[r, 1]
        return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))

    rings.sort(key=lambda r: -area(r))
    with open(sys.argv[2], "w") as f:
        n = sum(len(r) for r in rings)
        f.write(f"{n} 2 0 0\n")
        ids = {}
        for r in rings:
            for v in r:
                ids[v] = len(ids) + 1
                f.write(f"{ids[v]} {pts[v, 0]!r} {pts[v, 1]!r}\n")
        f.write(f"{n} 0\n")
        e = 0
        for r in rings:
            for a, b in zip(r, r[1:] + r[:1]):
                e += 1
                f.write(f"{e} {ids[a]} {ids[b]}\n")
        f.write("0\n")


if __name__ == "__main__":
    main()
