#!/usr/bin/env python3
"""δθ restricted to junctions, for comparing partitions whose separators are sampled
differently (bench/RESULTS.md, issue 5: MADD's separators are straight runs resampled at
≈ h, each sample adding a pair with δ = 0 to SPEC's δθ).

Usage: junction_angles.py PARTS.geojson
Reads a parts GeoJSON (paraquad partition -o), finds the separator edges (edges two parts
share, matched on exact coordinates, as tests/tools/check.py does), and prints JSON with
SPEC §2's δ over the pairs of separator edges at every vertex where three or more separator
edges meet: N_J (pairs), delta_theta_junctions (mean), its std, and the junction count.
"""
import json
import math
import sys
from collections import defaultdict


def main(path):
    with open(path) as f:
        gj = json.load(f)
    owner = defaultdict(set)
    for pi, ft in enumerate(gj["features"]):
        g = ft["geometry"]
        polys = [g["coordinates"]] if g["type"] == "Polygon" else g["coordinates"]
        for poly in polys:
            for ring in poly:
                pts = [tuple(p[:2]) for p in ring]
                if pts[0] == pts[-1]:
                    pts = pts[:-1]
                for a, b in zip(pts, pts[1:] + pts[:1]):
                    owner[(min(a, b), max(a, b))].add(pi)
    inc = defaultdict(list)
    for (a, b), parts in owner.items():
        if len(parts) >= 2:
            inc[a].append(b)
            inc[b].append(a)
    devs, junctions = [], 0
    for v, nbrs in inc.items():
        if len(nbrs) < 3:
            continue
        junctions += 1
        for i in range(len(nbrs)):
            for j in range(i + 1, len(nbrs)):
                d1 = (nbrs[i][0] - v[0], nbrs[i][1] - v[1])
                d2 = (nbrs[j][0] - v[0], nbrs[j][1] - v[1])
                th = math.atan2(abs(d1[0] * d2[1] - d1[1] * d2[0]), d1[0] * d2[0] + d1[1] * d2[1])
                devs.append(min(abs(th - k * math.pi / 2) for k in range(3)))
    mean = sum(devs) / len(devs) if devs else 0.0
    std = math.sqrt(sum((d - mean) ** 2 for d in devs) / len(devs)) if devs else 0.0
    print(json.dumps({"junctions": junctions, "N_J": len(devs),
                      "delta_theta_junctions": mean, "delta_theta_junctions_std": std}))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
