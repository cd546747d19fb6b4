#!/usr/bin/python3
"""bench/coast_gen.py (the random coast sweep's regions, issue 21): for 20 seeds the region
written is valid by checks written here apart from the generator's own (matplotlib's point
in polygon, a sorted sweep over all segments of all rings): every ring simple, every hole
strictly inside the outer ring, the holes pairwise disjoint and not nested, no two rings
closer than 1e-4 of the quad size; the same seed gives the same bytes, other seeds others.
Regression test CoastGen.RegionsAreValidAndReproducible.

  test_coast_gen.py [BENCH_DIR]
"""
import hashlib
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from matplotlib.path import Path

BENCH = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../../bench")
GEN = os.path.join(BENCH, "coast_gen.py")


def generate(seed, out, *extra):
    subprocess.run([sys.executable, GEN, str(seed), out, *extra], check=True)
    with open(out, "rb") as f:
        return f.read()


def cross(o, a, b):
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def meet(p, q, a, b):
    """Closed segments p-q and a-b (arrays of them) share a point."""
    d1, d2 = cross(p, q, a), cross(p, q, b)
    d3, d4 = cross(a, b, p), cross(a, b, q)
    hit = (d1 * d2 <= 0) & (d3 * d4 <= 0)
    col = (d1 == 0) & (d2 == 0)
    ov = ((np.minimum(p[..., 0], q[..., 0]) <= np.maximum(a[..., 0], b[..., 0])) &
          (np.minimum(a[..., 0], b[..., 0]) <= np.maximum(p[..., 0], q[..., 0])) &
          (np.minimum(p[..., 1], q[..., 1]) <= np.maximum(a[..., 1], b[..., 1])) &
          (np.minimum(a[..., 1], b[..., 1]) <= np.maximum(p[..., 1], q[..., 1])))
    return np.where(col, ov, hit)


def pt_seg(x, a, b):
    d = b - a
    t = np.clip(((x - a) * d).sum(-1) / np.maximum((d * d).sum(-1), 1e-300), 0, 1)
    return np.hypot(*(a + d * t[..., None] - x).T)


def problems(rings, size):
    out = []
    segs, ring_of, idx_of = [], [], []
    for r, ring in enumerate(rings):
        if len(ring) < 3:
            out.append(f"ring {r}: {len(ring)} vertices")
        segs.append(np.stack([ring, np.roll(ring, -1, axis=0)], axis=1))
        ring_of.append(np.full(len(ring), r))
        idx_of.append(np.arange(len(ring)))
    s = np.concatenate(segs)
    ring_of, idx_of = np.concatenate(ring_of), np.concatenate(idx_of)
    nring = np.array([len(r) for r in rings])
    pad = 1e-4 * size
    lo = np.minimum(s[:, 0, 0], s[:, 1, 0]) - pad
    hi = np.maximum(s[:, 0, 0], s[:, 1, 0]) + pad
    order = np.argsort(lo)
    lo_s = lo[order]
    for k in range(len(s)):
        # every segment whose x-range (padded) overlaps this one's, later in x order
        i = order[k]
        end = np.searchsorted(lo_s, hi[i], side="right")
        j = order[k + 1:end]
        if len(j) == 0:
            continue
        same = ring_of[j] == ring_of[i]
        n = nring[ring_of[i]]
        adj = same & (((idx_of[j] - idx_of[i]) % n == 1) | ((idx_of[i] - idx_of[j]) % n == 1))
        a, b = s[i, 0], s[i, 1]
        m = meet(a, b, s[j, 0], s[j, 1])
        if (m & ~adj).any():
            out.append(f"segments meet: ring {ring_of[i]} and ring(s) {sorted(set(ring_of[j][m & ~adj]))[:3]}")
            return out
        other = ~same
        if other.any():
            jj = j[other]
            d = np.minimum.reduce([pt_seg(a, s[jj, 0], s[jj, 1]), pt_seg(b, s[jj, 0], s[jj, 1]),
                                   pt_seg(s[jj, 0], a, b), pt_seg(s[jj, 1], a, b)])
            if (d < pad).any():
                out.append(f"rings {ring_of[i]} and {ring_of[jj][d < pad][0]} closer than 1e-4 h")
                return out
        # neighbours meet only at their shared vertex: not folded back onto each other
        for jn in j[adj]:
            u = s[i, 1] - s[i, 0]
            v = s[jn, 1] - s[jn, 0]
            if u[0] * v[1] - u[1] * v[0] == 0 and u @ v < 0:
                out.append(f"ring {ring_of[i]} folds back at segment {idx_of[i]}")
    outer = Path(rings[0])
    for r, ring in enumerate(rings[1:], 1):
        if not outer.contains_point(ring[0]):
            out.append(f"hole {r} not inside the outer ring")
    paths = [Path(r) for r in rings[1:]]
    for r, ring in enumerate(rings[1:]):
        for q, p in enumerate(paths):
            if q != r and p.contains_point(ring[0]):
                out.append(f"hole {r + 1} inside hole {q + 1}")
    area = lambda x: 0.5 * float(np.dot(x[:, 0], np.roll(x[:, 1], -1)) - np.dot(np.roll(x[:, 0], -1), x[:, 1]))
    if area(rings[0]) <= 0 or any(area(h) >= 0 for h in rings[1:]):
        out.append("orientation: outer not ccw or a hole not cw")
    return out


def main():
    failures = []
    digests = {}
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(1, 21):
            path = os.path.join(tmp, f"c{seed}.geojson")
            data = generate(seed, path)
            again = generate(seed, os.path.join(tmp, "again.geojson"))
            if data != again:
                failures.append(f"seed {seed}: two runs differ")
            digests[seed] = hashlib.sha256(data).hexdigest()
            gj = json.loads(data)
            feat = gj["features"][0]
            rings = [np.array(r[:-1], dtype=float) for r in feat["geometry"]["coordinates"]]
            closed = all(r[0] == r[-1] for r in feat["geometry"]["coordinates"])
            props = feat["properties"]
            p = ([] if closed else ["a ring not closed"]) + problems(rings, props["size"])
            ext = np.ptp(rings[0], axis=0).max()
            if not 5e3 <= ext <= 8e4:  # 10 to 50 km, fjords reach out further
                p.append(f"extent {ext:.0f} m")
            print(f"seed {seed}: {len(rings) - 1} islands, {props['fjords']} fjords, "
                  f"{props['pinches']} pinches, {props['pairs']} near pairs, extent {ext:.0f} m, "
                  f"size {props['size']}: {'; '.join(p) or 'valid'}")
            failures += [f"seed {seed}: {x}" for x in p]
        # Options are obeyed.
        forced = os.path.join(tmp, "forced.geojson")
        generate(7, forced, "--islands", "150", "--offset", "500000,3000000")
        feat = json.load(open(forced))["features"][0]
        rings = [np.array(r[:-1], dtype=float) for r in feat["geometry"]["coordinates"]]
        if len(rings) - 1 != 150 or abs(rings[0][:, 1].min() - 3e6) > 1e5:
            failures.append(f"--islands 150 --offset: {len(rings) - 1} islands, y from {rings[0][:, 1].min()}")
        failures += [f"forced: {x}" for x in problems(rings, feat["properties"]["size"])]
    if len(set(digests.values())) != len(digests):
        failures.append("different seeds gave the same region")
    print("\n".join(failures) or "all valid, reproducible, distinct")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
