#!/usr/bin/python3
"""Writes a Gmsh .geo for a region given as a Triangle .poly, for the Gmsh comparison.

  gmsh_geo.py REGION.poly OUT.geo H ALGORITHM

Gmsh's full-quad mode (blossom recombination, Mesh.RecombinationAlgorithm 3) subdivides its
mesh once, halving the edge length. So that Gmsh ends with the same boundary and size as
paraquad, it gets every other boundary vertex of each ring (a ring with an odd count keeps
one vertex more) and the size 2H; after subdivision its boundary has the same number of
segments, and its quads the edge length H.
ALGORITHM: 8 (frontal-Delaunay for quads) or 6 (Delaunay).
"""
import sys

from poly_rings import chain_rings


def read_poly(path):
    with open(path) as f:
        toks = [ln.split("#")[0].split() for ln in f]
    toks = [t for t in toks if t]
    nv = int(toks[0][0])
    pts = {int(t[0]): (float(t[1]), float(t[2])) for t in toks[1:1 + nv]}
    ns = int(toks[1 + nv][0])
    nxt = {}
    for t in toks[2 + nv:2 + nv + ns]:
        nxt[int(t[1])] = int(t[2])
    rings = [[pts[v] for v in ring] for ring in chain_rings(nxt)]
    return rings


def main():
    poly, out, h, algo = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
    rings = read_poly(poly)
    lines = ['SetFactory("Built-in");', f"lc = {2 * h!r};"]
    p = l = 0
    loops = []
    for ring in rings:
        keep = ring[::2]
        first = p + 1
        for x, y in keep:
            p += 1
            lines.append(f"Point({p}) = {{{x!r}, {y!r}, 0, lc}};")
        ids = list(range(first, p + 1))
        seg = []
        for a, b in zip(ids, ids[1:] + ids[:1]):
            l += 1
            lines.append(f"Line({l}) = {{{a}, {b}}};")
            seg.append(l)
        loops.append(len(loops) + 1)
        lines.append(f"Curve Loop({loops[-1]}) = {{{', '.join(map(str, seg))}}};")
    lines.append(f"Plane Surface(1) = {{{', '.join(map(str, loops))}}};")
    lines.append("Physical Surface(1) = {1};")
    lines += [f"Mesh.Algorithm = {algo};", "Mesh.RecombineAll = 1;",
              "Mesh.RecombinationAlgorithm = 3;", "Mesh.CrossFieldClosestPoint = 0;",
              "Mesh.CharacteristicLengthExtendFromBoundary = 1;",
              "Mesh.CharacteristicLengthFromPoints = 1;", "General.NumThreads = 1;"]
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
