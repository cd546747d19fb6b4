#!/usr/bin/python3
"""Writes a Triangle .poly with every segment of a region split at its midpoint.

  poly_midpoints.py REGION.poly OUT.poly

bench/headline.sh: Gmsh meshes a boundary prepared at h at size h, and its full-quad split
halves every edge, the boundary's included (the new vertex at the middle of each straight
segment). paraquad gets this file, the same rings split at their midpoints, and the size h/2:
both meshes then have the same boundary vertices and about the same number of quads.
The rings keep their order and orientation.
"""
import sys

from gmsh_geo import read_poly


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rings = read_poly(sys.argv[1])
    with open(sys.argv[2], "w") as f:
        n = 2 * sum(len(r) for r in rings)
        f.write(f"{n} 2 0 0\n")
        k = 0
        firsts = []
        for ring in rings:
            firsts.append(k + 1)
            for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1]):
                k += 1
                f.write(f"{k} {x0!r} {y0!r}\n")
                k += 1
                f.write(f"{k} {(x0 + x1) / 2!r} {(y0 + y1) / 2!r}\n")
        f.write(f"{n} 0\n")
        e = 0
        for first, ring in zip(firsts, rings):
            m = 2 * len(ring)
            for i in range(m):
                e += 1
                f.write(f"{e} {first + i} {first + (i + 1) % m}\n")
        f.write("0\n")


if __name__ == "__main__":
    main()
