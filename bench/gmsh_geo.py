#!/usr/bin/python3
"""Writes a Gmsh .geo for a region given as a Triangle .poly, for the Gmsh comparison.

  gmsh_geo.py REGION.poly OUT.geo H ALGORITHM [--whole] [--gmsh-defaults]

Gmsh's full-quad mode (blossom recombination, Mesh.RecombinationAlgorithm 3) subdivides its
mesh once, halving the edge length. So that Gmsh ends with the same boundary and size as
paraquad, it gets every other boundary vertex of each ring (a ring with an odd count keeps
one vertex more) and the size 2H; after subdivision its boundary has the same number of
segments, and its quads the edge length H. Where two of the halved rings' chords would cross
(a spike or a pinch of the coastline, one vertex wide), the dropped vertex of each crossing
chord is kept, until no chords cross: on a boundary that crosses itself Gmsh splits edges and
retries, then leaves the surface empty (the Gulf at 400 m: 20 minutes of retries); there its
boundary is finer than paraquad's.
The count of vertices kept back is printed on stderr.
ALGORITHM: 8 (frontal-Delaunay for quads) or 6 (Delaunay).
--whole: Gmsh gets every vertex of the rings and the size H (bench/headline.sh: Gmsh meshes
the boundary prepared at H, at H; its split gives edges of H/2, and paraquad meshes the same
rings split at their midpoints, at H/2; bench/poly_midpoints.py).
--threshold HMIN HMAX GRADE: a graded size (paraquad's --size-min/--size-max/--grade distance
rule, h = HMIN + GRADE * d up to HMAX, d the distance to the boundary) as Gmsh's Distance field
on every curve (20 points per curve) and a linear Threshold field, set as the background field
(sizes from points, from the boundary and from curvature off; doubled like H unless --whole).
--gmsh-defaults: only the all-quad settings (algorithm, RecombineAll 1,
RecombinationAlgorithm 3, one thread) are written, every other option left at Gmsh's default;
without it the .geo also sets Mesh.CrossFieldClosestPoint = 0 (Gmsh 4.8's default is 1) as
bench/mesh_vs_gmsh.sh always has.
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


def _orient(a, b, c):
    d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (d > 0) - (d < 0)


def _cross(a, b, c, d):
    """Whether segments ab and cd meet (touching included), given that they share no end."""
    o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
    if o1 != o2 and o3 != o4:
        return True

    def on(p, q, r):  # r on segment pq, given collinear
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])
    return ((o1 == 0 and on(a, b, c)) or (o2 == 0 and on(a, b, d)) or
            (o3 == 0 and on(c, d, a)) or (o4 == 0 and on(c, d, b)))


def crossing_segments(segs):
    """Indices of the segments (pairs of points with vertex ids) that meet another segment
    other than at a shared end: a uniform grid of the segments' boxes."""
    if not segs:
        return set()
    xs = [c for (p, q, _, _) in segs for c in (p[0], q[0])]
    ys = [c for (p, q, _, _) in segs for c in (p[1], q[1])]
    x0, y0 = min(xs), min(ys)
    cell = max(max(xs) - x0, max(ys) - y0) / max(1.0, len(segs) ** 0.5) or 1.0
    grid = {}
    for s, (p, q, _, _) in enumerate(segs):
        for i in range(int((min(p[0], q[0]) - x0) / cell), int((max(p[0], q[0]) - x0) / cell) + 1):
            for j in range(int((min(p[1], q[1]) - y0) / cell), int((max(p[1], q[1]) - y0) / cell) + 1):
                grid.setdefault((i, j), []).append(s)
    bad = set()
    for members in grid.values():
        for x, s in enumerate(members):
            p, q, u, v = segs[s]
            for t in members[x + 1:]:
                r, w, m, n = segs[t]
                if {u, v} & {m, n}:
                    continue
                if _cross(p, q, r, w):
                    bad.update((s, t))
    return bad


def halved_rings(rings):
    """Every other vertex of each ring (index 0, 2, ...), with the dropped vertex kept back
    in every chord that crosses another, until none does. Returns (rings, kept back)."""
    keep = [[k % 2 == 0 for k in range(len(r))] for r in rings]
    kept_back = 0
    while True:
        segs = []
        for ri, ring in enumerate(rings):
            ids = [k for k in range(len(ring)) if keep[ri][k]]
            for a, b in zip(ids, ids[1:] + ids[:1]):
                segs.append((ring[a], ring[b], (ri, a), (ri, b)))
        bad = crossing_segments(segs)
        added = 0
        for s in bad:
            (ri, a), (_, b) = segs[s][2], segs[s][3]
            n = len(rings[ri])
            k = (a + 1) % n
            while k != b:  # the chord's dropped vertices
                if not keep[ri][k]:
                    keep[ri][k] = True
                    added += 1
                k = (k + 1) % n
        if not added:
            return [[p for k, p in enumerate(r) if keep[ri][k]] for ri, r in enumerate(rings)], kept_back
        kept_back += added


def main():
    argv = sys.argv[1:]
    threshold = None
    if "--threshold" in argv:
        i = argv.index("--threshold")
        threshold = [float(v) for v in argv[i + 1:i + 4]]
        if len(threshold) != 3 or not 0 < threshold[0] < threshold[1] or threshold[2] <= 0:
            sys.exit(__doc__)
        del argv[i:i + 4]
    flags = {a for a in argv if a.startswith("--")}
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 4 or flags - {"--whole", "--gmsh-defaults"}:
        sys.exit(__doc__)
    poly, out, h, algo = args[0], args[1], float(args[2]), int(args[3])
    if "--whole" in flags:
        rings, lc = read_poly(poly), h
    else:
        rings, kept_back = halved_rings(read_poly(poly))
        lc = 2 * h
        if kept_back:
            print(f"gmsh_geo.py: {kept_back} dropped vertices kept back where halved chords crossed",
                  file=sys.stderr)
    lines = ['SetFactory("Built-in");', f"lc = {lc!r};"]
    p = l = 0
    loops = []
    for ring in rings:
        first = p + 1
        for x, y in ring:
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
    if "--gmsh-defaults" in flags:
        lines += [f"Mesh.Algorithm = {algo};", "Mesh.RecombineAll = 1;",
                  "Mesh.RecombinationAlgorithm = 3;", "General.NumThreads = 1;"]
    else:
        lines += [f"Mesh.Algorithm = {algo};", "Mesh.RecombineAll = 1;",
                  "Mesh.RecombinationAlgorithm = 3;", "Mesh.CrossFieldClosestPoint = 0;",
                  "Mesh.CharacteristicLengthExtendFromBoundary = 1;",
                  "Mesh.CharacteristicLengthFromPoints = 1;", "General.NumThreads = 1;"]
    if threshold:
        h_min, h_max, grade = threshold
        scale = 1.0 if "--whole" in flags else 2.0
        lines += [f"Field[1] = Distance;", f"Field[1].CurvesList = {{1:{l}}};",
                  "Field[1].NumPointsPerCurve = 20;", "Field[2] = Threshold;",
                  "Field[2].InField = 1;", f"Field[2].SizeMin = {scale * h_min!r};",
                  f"Field[2].SizeMax = {scale * h_max!r};", "Field[2].DistMin = 0;",
                  f"Field[2].DistMax = {(h_max - h_min) / grade!r};", "Background Field = 2;",
                  "Mesh.CharacteristicLengthFromPoints = 0;",
                  "Mesh.CharacteristicLengthExtendFromBoundary = 0;",
                  "Mesh.CharacteristicLengthFromCurvature = 0;"]
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
