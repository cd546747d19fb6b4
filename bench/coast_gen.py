#!/usr/bin/python3
"""Random coast-like regions for the sweep (issue 21, item 3), deterministic for a seed.

  coast_gen.py SEED OUT.geojson [--islands N] [--pairs N] [--fjords N] [--pinches N]
                                [--extent M] [--offset X,Y]

writes one polygon with holes (a GeoJSON FeatureCollection of one Polygon feature, planar
metres, property "crs": "EPSG:32615") — the water: a fractal (midpoint-displacement) outer
shoreline, with long thin fjords cut into the land and headlands pinching the water almost
shut, and tens to hundreds of islands (fractal or simple polygons, the holes), some in
near-touching pairs. Unset options are drawn from the seed. The feature's properties also
give "size": the quad edge length the sweep meshes it at (about 2 000 to 20 000 quads),
and what was made (the gaps of the near-touching pairs and pinches, relative and absolute).

Every region is checked before it is written, on the coordinates as written: every ring
simple (no two segments meet except neighbours at their shared vertex), every island
strictly inside the outer ring, the islands pairwise disjoint and not nested. The same
checks are `check_region`, used by bench/test_coast_gen.py. Python 3 and numpy only.
"""
import argparse
import json
import math
import sys

import numpy as np

# ---------------------------------------------------------------- geometry


def seg_array(ring):
    """(n, 4) segments of a closed ring given as (n, 2) vertices (not repeated)."""
    return np.hstack([ring, np.roll(ring, -1, axis=0)])


def orient(ax, ay, bx, by, cx, cy):
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def point_seg_dist(px, py, s):
    ax, ay, bx, by = s[:, 0], s[:, 1], s[:, 2], s[:, 3]
    dx, dy = bx - ax, by - ay
    ll = dx * dx + dy * dy
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(ll > 0, ((px - ax) * dx + (py - ay) * dy) / np.where(ll > 0, ll, 1), 0.0)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(ax + t * dx - px, ay + t * dy - py)


def segs_intersect(s, u):
    """Closed segments s[i] and u[i] meet (touching counts), row by row."""
    o1 = orient(s[:, 0], s[:, 1], s[:, 2], s[:, 3], u[:, 0], u[:, 1])
    o2 = orient(s[:, 0], s[:, 1], s[:, 2], s[:, 3], u[:, 2], u[:, 3])
    o3 = orient(u[:, 0], u[:, 1], u[:, 2], u[:, 3], s[:, 0], s[:, 1])
    o4 = orient(u[:, 0], u[:, 1], u[:, 2], u[:, 3], s[:, 2], s[:, 3])
    proper = (o1 * o2 <= 0) & (o3 * o4 <= 0)
    # Collinear pairs pass the sign test whether or not they overlap: decide by boxes.
    coll = (o1 == 0) & (o2 == 0)
    boxes = ((np.minimum(s[:, 0], s[:, 2]) <= np.maximum(u[:, 0], u[:, 2])) &
             (np.minimum(u[:, 0], u[:, 2]) <= np.maximum(s[:, 0], s[:, 2])) &
             (np.minimum(s[:, 1], s[:, 3]) <= np.maximum(u[:, 1], u[:, 3])) &
             (np.minimum(u[:, 1], u[:, 3]) <= np.maximum(s[:, 1], s[:, 3])))
    return np.where(coll, boxes, proper)


def seg_seg_dist(s, u):
    d = np.minimum.reduce([point_seg_dist(u[:, 0], u[:, 1], s), point_seg_dist(u[:, 2], u[:, 3], s),
                           point_seg_dist(s[:, 0], s[:, 1], u), point_seg_dist(s[:, 2], s[:, 3], u)])
    return np.where(segs_intersect(s, u), 0.0, d)


class SegGrid:
    """Uniform buckets of segments (each with an owner id), for near-segment queries."""

    def __init__(self, cell):
        self.cell = cell
        self.buckets = {}
        self.segs = []
        self.owner = []

    def _cells(self, s, pad):
        c = self.cell
        x0 = math.floor((min(s[0], s[2]) - pad) / c)
        x1 = math.floor((max(s[0], s[2]) + pad) / c)
        y0 = math.floor((min(s[1], s[3]) - pad) / c)
        y1 = math.floor((max(s[1], s[3]) + pad) / c)
        for i in range(x0, x1 + 1):
            for j in range(y0, y1 + 1):
                yield (i, j)

    def add(self, segs, owner):
        for s in segs:
            k = len(self.segs)
            self.segs.append(s)
            self.owner.append(owner)
            for c in self._cells(s, 0.0):
                self.buckets.setdefault(c, []).append(k)

    def near(self, segs, dist):
        """(query index, stored index) pairs whose boxes, padded by dist, share a cell."""
        qi, si = [], []
        for q, s in enumerate(segs):
            found = set()
            for c in self._cells(s, dist):
                found.update(self.buckets.get(c, ()))
            qi.extend([q] * len(found))
            si.extend(found)
        return np.array(qi, dtype=np.int64), np.array(si, dtype=np.int64)

    def min_dist(self, segs, dist, skip_owner=None):
        """The smallest distance from segs to stored segments, if below dist (else inf),
        and the owners below dist."""
        qi, si = self.near(segs, dist)
        if len(qi) == 0:
            return math.inf, set()
        own = np.array(self.owner)[si]
        if skip_owner is not None:
            keep = own != skip_owner
            qi, si, own = qi[keep], si[keep], own[keep]
            if len(qi) == 0:
                return math.inf, set()
        d = seg_seg_dist(np.asarray(segs)[qi], np.array(self.segs)[si])
        close = d < dist
        if not close.any():
            return math.inf, set()
        return float(d.min()), set(own[close].tolist())


def ring_simple(ring):
    """No two segments of the ring meet, except neighbours at their shared vertex (and
    neighbours must not fold back onto each other). Bucketed, exact orientation signs."""
    n = len(ring)
    if n < 3:
        return False
    s = seg_array(ring)
    if np.any((s[:, 0] == s[:, 2]) & (s[:, 1] == s[:, 3])):
        return False
    if abs(ring_area(ring)) <= 0:
        return False
    lens = np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1])
    g = SegGrid(max(float(np.median(lens)) * 2.0, 1e-9))
    g.add(s, 0)
    qi, si = g.near(s, 0.0)
    keep = qi < si
    qi, si = qi[keep], si[keep]
    adj = (si == qi + 1) | ((qi == 0) & (si == n - 1))
    # Non-neighbours: must not meet at all.
    nq, ns = qi[~adj], si[~adj]
    if len(nq) and segs_intersect(s[nq], s[ns]).any():
        return False
    # Neighbours share one vertex; they must not overlap along a line (a fold back).
    aq, as_ = qi[adj], si[adj]
    if len(aq):
        a, b = s[aq], s[as_]
        # the vertex shared is a's end (a = i, b = i + 1) or b's end (wrap: a = 0, b = n - 1)
        wrap = (aq == 0) & (as_ == n - 1)
        first, second = np.where(wrap[:, None], b, a), np.where(wrap[:, None], a, b)
        ux, uy = first[:, 0] - first[:, 2], first[:, 1] - first[:, 3]
        vx, vy = second[:, 2] - second[:, 0], second[:, 3] - second[:, 1]
        cross = ux * vy - uy * vx
        dot = ux * vx + uy * vy
        if np.any((cross == 0) & (dot > 0)):
            return False
    return True


def ring_area(r):
    x, y = r[:, 0], r[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def point_in_ring(p, ring):
    """Even-odd crossing test (p not on the ring)."""
    x, y = ring[:, 0], ring[:, 1]
    x2, y2 = np.roll(x, -1), np.roll(y, -1)
    cond = (y > p[1]) != (y2 > p[1])
    with np.errstate(invalid="ignore", divide="ignore"):
        xc = x + (p[1] - y) * (x2 - x) / (y2 - y)
    return bool(np.count_nonzero(cond & (p[0] < xc)) % 2)


def check_region(outer, holes):
    """The region's validity, by the checks above: returns a list of problems (empty when
    valid). Independent of paraquad."""
    problems = []
    if not ring_simple(outer):
        problems.append("outer ring not simple")
    for k, h in enumerate(holes):
        if not ring_simple(h):
            problems.append(f"hole {k} not simple")
    if problems:
        return problems
    allseg = [seg_array(outer)] + [seg_array(h) for h in holes]
    lens = np.concatenate([np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]) for s in allseg])
    g = SegGrid(float(np.median(lens)) * 2.0)
    for k, s in enumerate(allseg):
        g.add(s, k)
    owner = np.array(g.owner)
    segs = np.array(g.segs)
    qi, si = g.near(segs, 0.0)
    keep = owner[qi] < owner[si]
    qi, si = qi[keep], si[keep]
    if len(qi):
        hit = segs_intersect(segs[qi], segs[si])
        if hit.any():
            pairs = sorted({(int(owner[a]), int(owner[b])) for a, b in zip(qi[hit], si[hit])})
            problems.append(f"rings meet (0 = outer, k = hole k - 1): {pairs[:5]}")
            return problems
    for k, h in enumerate(holes):
        if not point_in_ring(h[0], outer):
            problems.append(f"hole {k} not inside the outer ring")
    # No hole inside another: test each hole's first vertex against holes whose box holds it.
    boxes = np.array([[h[:, 0].min(), h[:, 1].min(), h[:, 0].max(), h[:, 1].max()] for h in holes]) \
        if holes else np.zeros((0, 4))
    for k, h in enumerate(holes):
        p = h[0]
        cand = np.nonzero((boxes[:, 0] <= p[0]) & (p[0] <= boxes[:, 2]) &
                          (boxes[:, 1] <= p[1]) & (p[1] <= boxes[:, 3]))[0]
        for j in cand:
            if j != k and point_in_ring(p, holes[j]):
                problems.append(f"hole {k} inside hole {j}")
    return problems


# ---------------------------------------------------------------- shapes


def midpoint_displace(ring, spacing, rough, decay, rng):
    """Midpoint displacement: every edge longer than spacing split at its midpoint moved
    along the edge normal by N(0, 1) · rough · length; rough shrinks by decay each level."""
    pts = np.asarray(ring, dtype=float)
    while True:
        nxt = np.roll(pts, -1, axis=0)
        d = nxt - pts
        ln = np.hypot(d[:, 0], d[:, 1])
        if ln.max() <= spacing:
            return pts
        split = ln > spacing
        normal = np.stack([-d[:, 1], d[:, 0]], axis=1)
        mid = 0.5 * (pts + nxt) + normal * (rough * rng.standard_normal(len(pts)))[:, None]
        out = []
        for i in range(len(pts)):
            out.append(pts[i])
            if split[i]:
                out.append(mid[i])
        pts = np.array(out)
        rough *= decay


def blob(center, radius, nbase, rng, jitter=0.3):
    a = np.sort(rng.uniform(0, 2 * math.pi, nbase))
    a += np.linspace(0, 2 * math.pi, nbase, endpoint=False) - a  # evenly spread ...
    a += rng.uniform(-0.3, 0.3, nbase) * (2 * math.pi / nbase)   # ... then jittered
    r = radius * (1 + jitter * rng.uniform(-1, 1, nbase))
    return np.stack([center[0] + r * np.cos(a), center[1] + r * np.sin(a)], axis=1)


def fractal_ring(center, radius, spacing, rng, nbase=7, tries=20):
    rough = rng.uniform(0.12, 0.3)
    for _ in range(tries):
        r = midpoint_displace(blob(center, radius, nbase, rng), spacing, rough, 0.8, rng)
        if ring_simple(r):
            return r
        rough *= 0.7
    return blob(center, radius, max(nbase, 12), rng, jitter=0.1)


def simple_island(center, radius, spacing, rng):
    """A simple polygon: an ellipse, a rectangle or an irregular star, edges about spacing."""
    kind = rng.integers(3)
    rot = rng.uniform(0, math.pi)
    c, s = math.cos(rot), math.sin(rot)
    if kind == 0:
        ax, by = radius, radius * rng.uniform(0.35, 1.0)
        n = max(6, int(2 * math.pi * radius / spacing))
        t = np.linspace(0, 2 * math.pi, n, endpoint=False)
        p = np.stack([ax * np.cos(t), by * np.sin(t)], axis=1)
    elif kind == 1:
        w, h = radius, radius * rng.uniform(0.3, 1.0)
        corners = np.array([[-w, -h], [w, -h], [w, h], [-w, h]])
        p = []
        for i in range(4):
            a, b = corners[i], corners[(i + 1) % 4]
            m = max(1, int(np.hypot(*(b - a)) / spacing))
            for j in range(m):
                p.append(a + (b - a) * j / m)
        p = np.array(p)
    else:
        n = rng.integers(6, 14)
        t = np.linspace(0, 2 * math.pi, n, endpoint=False)
        r = radius * rng.uniform(0.55, 1.0, n)
        p = np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
    p = p @ np.array([[c, s], [-s, c]])
    return p + np.asarray(center)


def ccw(r):
    return r if ring_area(r) > 0 else r[::-1].copy()


def cw(r):
    return r if ring_area(r) < 0 else r[::-1].copy()


def loguniform(rng, a, b):
    return float(math.exp(rng.uniform(math.log(a), math.log(b))))


# ---------------------------------------------------------------- the region


def polyline_segs(p):
    return np.hstack([p[:-1], p[1:]])


def ray_hit(s, origin, direction):
    """Distance along the ray to the first crossing of the segments s (or inf)."""
    ax, ay = s[:, 0] - origin[0], s[:, 1] - origin[1]
    ex, ey = s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]
    dx, dy = direction
    den = dx * ey - dy * ex
    with np.errstate(invalid="ignore", divide="ignore"):
        t = (ax * ey - ay * ex) / den
        u = (ax * dy - ay * dx) / den
    ok = (den != 0) & (t > 1e-9) & (u >= 0) & (u <= 1)
    return float(t[ok].min()) if ok.any() else math.inf


def cut_feature(outer, h, rng, kind, made):
    """A fjord (water cut outwards into the land: a long thin inlet) or a headland (land
    pushed inwards until it almost reaches the opposite shore: a pinch). Returns the new
    ring or None when this attempt did not fit."""
    n = len(outer)
    i = int(rng.integers(n))
    width = loguniform(rng, 0.6 * h, 3.0 * h) if kind == "fjord" else loguniform(rng, 1.0 * h, 4.0 * h)
    # The mouth: the chord from vertex i to the first vertex j at least 2.2 widths away;
    # the vertices between are replaced by the feature's outline.
    j = None
    for step in range(1, 40):
        if np.hypot(*(outer[(i + step) % n] - outer[i])) >= 2.2 * width:
            j = (i + step) % n
            break
    if j is None or j < i:
        return None
    p0, p1 = outer[i], outer[j]
    d = p1 - p0
    ln = float(np.hypot(*d))
    t = d / ln
    inward = np.array([-t[1], t[0]])  # ring is ccw: the interior (water) is on the left
    base = 0.5 * (p0 + p1)
    kept = seg_array(outer)[[k for k in range(n) if not i <= k < j]]
    if kind == "fjord":
        across = ray_hit(kept, base, inward)
        length = rng.uniform(8, 25) * h
        direction = -inward
        gap = None
    else:
        across = ray_hit(kept, base, inward)
        if not math.isfinite(across) or across < 4 * h:
            return None
        rel = loguniform(rng, 1e-3, 1e-1)
        gap = rel * across
        length = across - gap
        direction = inward
    # Centre line: gently meandering, vertices about h apart.
    m = max(2, int(length / h))
    bend = rng.uniform(-0.4, 0.4) if kind == "fjord" else 0.0
    ang = math.atan2(direction[1], direction[0])
    c = [base.copy()]
    heading = ang
    for k in range(m):
        heading = ang + bend * math.sin(math.pi * (k + 1) / m) if kind == "fjord" else ang
        c.append(c[-1] + (length / m) * np.array([math.cos(heading), math.sin(heading)]))
    c = np.array(c)
    half = 0.5 * width
    tang = np.gradient(c, axis=0)
    tang /= np.hypot(tang[:, 0], tang[:, 1])[:, None]
    nrm = np.stack([-tang[:, 1], tang[:, 0]], axis=1)
    left, right = c + half * nrm, c - half * nrm
    # Walking the ring from p0 to p1 we meet the bank on p0's side first.
    if np.hypot(*(left[0] - p0)) < np.hypot(*(right[0] - p0)):
        first, second = left, right
    else:
        first, second = right, left
    outline = np.vstack([first, second[::-1]])
    new = np.vstack([outer[:i + 1], outline, outer[j:]])
    if not ring_simple(new):
        return None
    # Keep it clear of the rest of the coast (except the pinch's own tip gap).
    # (the banks from their second vertex on: near the mouth the coast is close by design)
    feat = polyline_segs(np.vstack([first[2:], second[:1:-1]]))
    rest = kept
    g = SegGrid(2 * h)
    g.add(rest, 0)
    need = min(width, h) if gap is None else 0.5 * gap
    dmin, _ = g.min_dist(feat, need)
    if dmin < need:
        return None
    if kind == "pinch":
        dtip, _ = g.min_dist(feat, 2 * gap + 2 * h)
        made.append({"kind": "pinch", "gap_m": round(dtip, 4), "gap_rel": round(dtip / across, 6),
                     "width_m": round(width, 2)})
    else:
        made.append({"kind": "fjord", "width_m": round(width, 2), "length_m": round(length, 1)})
    return new


def generate(seed, islands=None, pairs=None, fjords=None, pinches=None, extent=None, offset=None):
    rng = np.random.default_rng(seed)
    L = extent if extent else loguniform(rng, 10e3, 50e3)
    n_isl = islands if islands is not None else int(rng.choice([0, 10, 30, 60, 120, 200, 300]) *
                                                     rng.uniform(0.5, 1.0))
    n_pairs = pairs if pairs is not None else int(rng.integers(0, 6))
    n_fj = fjords if fjords is not None else int(rng.integers(0, 4))
    n_pi = pinches if pinches is not None else int(rng.integers(0, 3))
    # The size: about 3 000 quads of open water, more with many islands (each island wants
    # a few quads across its neighbourhood).
    h = L / (55 + 0.25 * n_isl)
    made = []
    # Outer shoreline: a jittered blob, midpoint-displaced until every edge is below
    # 'spacing' in [h, 1.8 h]: the edges end between about h/2 and 1.8 h, the band the
    # mesher keeps as it is at size h (shorter segments it merges, which moves the boundary:
    # with spacing in [0.6 h, h] the first sweep's seed 4 lost 0.33 % of its area so).
    centre = np.array([L / 2, L / 2])
    spacing = h * rng.uniform(1.0, 1.8)
    outer = ccw(fractal_ring(centre, 0.45 * L, spacing, rng, nbase=int(rng.integers(6, 14))))
    for kind, count in (("fjord", n_fj), ("pinch", n_pi)):
        for _ in range(count):
            for _attempt in range(30):
                new = cut_feature(outer, h, rng, kind, made)
                if new is not None:
                    outer = ccw(new)
                    break
    # Islands: placed one by one, at least 'clear' from the coast and every other island.
    grid = SegGrid(2 * h)
    grid.add(seg_array(outer), -1)
    holes, boxes = [], []
    xmin, ymin = outer.min(axis=0)
    xmax, ymax = outer.max(axis=0)

    def place(ring, clear, skip=None):
        if not ring_simple(ring):
            return False
        segs = seg_array(ring)
        d, _ = grid.min_dist(segs, clear, skip_owner=skip)
        if d < clear:
            return False
        if not point_in_ring(ring[0], outer):
            return False
        # Boundaries apart: one island could still hold the other (boxes nested).
        lo, hi = ring.min(axis=0), ring.max(axis=0)
        for k, (hlo, hhi) in enumerate(boxes):
            if k == skip:
                continue
            if np.all(hlo <= lo) and np.all(hi <= hhi) and point_in_ring(ring[0], holes[k]):
                return False
            if np.all(lo <= hlo) and np.all(hhi <= hi) and point_in_ring(holes[k][0], ring):
                return False
        return True

    def add(ring):
        grid.add(seg_array(ring), len(holes))
        holes.append(ring)
        boxes.append((ring.min(axis=0), ring.max(axis=0)))

    # Near-touching pairs first (so that they fit among many islands): a new island moved
    # towards an existing one until the gap is rel · (the pair's typical size), rel in
    # [1e-3, 1e-1].
    n_done = 0
    tries = 0
    while n_done < n_pairs and tries < 60:
        tries += 1
        rad = loguniform(rng, 1.0 * h, 3.0 * h)
        cen = np.array([rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)])
        sp = h * rng.uniform(1.0, 1.8)
        a = fractal_ring(cen, rad, sp, rng, nbase=6) if rng.uniform() < 0.5 else \
            simple_island(cen, rad, sp, rng)
        if not place(a, 3.0 * h + 2 * rad):
            continue
        ka = len(holes)
        add(a)
        rel = loguniform(rng, 1e-3, 1e-1)
        rad_b = loguniform(rng, 1.0 * h, 3.0 * h)
        gap = rel * (rad + rad_b)  # the typical size: the pair's mean diameter
        th = rng.uniform(0, 2 * math.pi)
        u = np.array([math.cos(th), math.sin(th)])
        b = simple_island(cen + u * (rad * 1.6 + rad_b * 1.6 + gap), rad_b, sp, rng) \
            if rng.uniform() < 0.5 else fractal_ring(cen + u * (2.0 * (rad + rad_b)), rad_b, sp, rng, 6)
        # Move b towards a by (distance - gap): the distance can only fall by the move.
        sa = seg_array(a)
        ok = False
        for _ in range(8):
            sb = seg_array(b)
            qi = np.repeat(np.arange(len(sb)), len(sa))
            si = np.tile(np.arange(len(sa)), len(sb))
            dist = float(seg_seg_dist(sb[qi], sa[si]).min())
            if dist <= 0:
                break
            if dist <= gap * 1.05:
                ok = True
                break
            b = b - u * (dist - gap)
        if ok and place(b, 1.0 * h, skip=ka) and \
                grid.min_dist(seg_array(b), 0.5 * gap)[0] >= 0.5 * gap:
            add(b)
            made.append({"kind": "pair", "gap_m": round(dist, 4), "gap_rel": round(rel, 6)})
            n_done += 1
        else:
            # keep a as an ordinary island
            pass
    tries = 0
    isl_fractal_share = rng.uniform(0, 1)
    while len(holes) < n_isl and tries < 40 * max(n_isl, 1):
        tries += 1
        rad = loguniform(rng, 0.8 * h, 3.0 * h)
        cen = np.array([rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)])
        sp = h * rng.uniform(1.0, 1.8)
        if rng.uniform() < isl_fractal_share:
            ring = fractal_ring(cen, rad, sp, rng, nbase=int(rng.integers(5, 9)))
        else:
            ring = simple_island(cen, rad, sp, rng)
        if place(ring, 1.0 * h):
            add(ring)
    # Offset: coordinates around the origin of a UTM zone, sometimes far (y about 3e6).
    if offset is not None:
        off = np.array(offset, dtype=float)
    elif rng.uniform() < 0.4:
        off = np.array([rng.uniform(2e5, 8e5), rng.uniform(2.5e6, 3.5e6)])
    else:
        off = np.array([rng.uniform(0, 1e5), rng.uniform(0, 1e5)])
    outer = np.round(ccw(outer) + off, 3)
    holes = [np.round(cw(hh) + off, 3) for hh in holes]
    info = {"seed": seed, "extent_m": round(L, 1), "size": round(h, 3),
            "offset": [round(float(x), 1) for x in off], "islands": len(holes),
            "fjords": sum(1 for m in made if m["kind"] == "fjord"),
            "pinches": sum(1 for m in made if m["kind"] == "pinch"),
            "pairs": sum(1 for m in made if m["kind"] == "pair"), "features": made}
    return outer, holes, info


def to_geojson(outer, holes, info):
    def ring(r):
        c = [[float(x), float(y)] for x, y in r]
        return c + [c[0]]
    props = {"name": f"coast_{info['seed']}", "crs": "EPSG:32615", **info}
    gj = {"type": "FeatureCollection",
          "features": [{"type": "Feature", "properties": props,
                        "geometry": {"type": "Polygon",
                                     "coordinates": [ring(outer)] + [ring(h) for h in holes]}}]}
    return json.dumps(gj, separators=(",", ":")) + "\n"


def read_geojson(path):
    with open(path) as f:
        gj = json.load(f)
    g = gj["features"][0]["geometry"]
    rings = [np.array(r[:-1], dtype=float) for r in g["coordinates"]]
    return rings[0], rings[1:], gj["features"][0]["properties"]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seed", type=int)
    ap.add_argument("out")
    ap.add_argument("--islands", type=int)
    ap.add_argument("--pairs", type=int, help="near-touching island pairs")
    ap.add_argument("--fjords", type=int)
    ap.add_argument("--pinches", type=int)
    ap.add_argument("--extent", type=float, help="metres (default: 10 to 50 km from the seed)")
    ap.add_argument("--offset", help="X,Y added to every coordinate (default: from the seed)")
    a = ap.parse_args(argv)
    off = [float(v) for v in a.offset.split(",")] if a.offset else None
    outer, holes, info = generate(a.seed, a.islands, a.pairs, a.fjords, a.pinches, a.extent, off)
    problems = check_region(outer, holes)
    if problems:
        print(f"coast_gen.py: seed {a.seed}: invalid region: {problems}", file=sys.stderr)
        return 1
    with open(a.out, "w") as f:
        f.write(to_geojson(outer, holes, info))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
