#!/usr/bin/env python3
"""--domain from land polygons (issue 22 item 7), checked with GEOS (python3-gdal's ogr):

  domain_from_land.py PARAQUAD OUTDIR GULF.geojson[.gz] W,S,E,N

turns the bundled Gulf of Mexico (water) into land: a box around the domain minus the
water (GEOS), written as OUTDIR/land.geojson in EPSG:6372. Then `paraquad info land.geojson
--domain W,S,E,N -o water.poly` must give the water of the bundled region inside the box
(its largest piece): the same area (1e-9 relative) and a symmetric difference below 1e-9 of
it; the segments of marker 2 (open boundary) exactly on the box's sides (both ends on one
side line), with the length of the box's boundary inside the water, and every other
segment off them; `paraquad mesh` of it writes a model grid with open segments.
Exit 0 when all hold, else 1 with the reasons.
"""
import gzip
import json
import subprocess
import sys
from pathlib import Path

from osgeo import ogr

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def box(w, s, e, n):
    ring = ogr.Geometry(ogr.wkbLinearRing)
    for x, y in [(w, s), (e, s), (e, n), (w, n), (w, s)]:
        ring.AddPoint_2D(x, y)
    poly = ogr.Geometry(ogr.wkbPolygon)
    poly.AddGeometry(ring)
    return poly


def read_poly(path):
    """Triangle .poly: vertices, segments (a, b, marker), holes ignored."""
    rows = [l.split() for l in Path(path).read_text().splitlines()
            if l.strip() and not l.lstrip().startswith("#")]
    nv = int(rows[0][0])
    xy = {int(r[0]): (float(r[1]), float(r[2])) for r in rows[1:1 + nv]}
    ns = int(rows[1 + nv][0])
    segments = [(int(r[1]), int(r[2]), int(r[3])) for r in rows[2 + nv:2 + nv + ns]]
    return xy, segments


def polygon_of(xy, segments):
    """The rings the segments close, as one OGR polygon set (even-odd: GEOS sorts it out)."""
    nxt = {a: b for a, b, _ in segments}
    seen, rings = set(), []
    for start in nxt:
        if start in seen:
            continue
        ring = ogr.Geometry(ogr.wkbLinearRing)
        v = start
        while v not in seen:
            seen.add(v)
            ring.AddPoint_2D(*xy[v])
            v = nxt[v]
        ring.AddPoint_2D(*xy[start])
        p = ogr.Geometry(ogr.wkbPolygon)
        p.AddGeometry(ring)
        rings.append(p)
    rings.sort(key=lambda p: -p.GetArea())
    out = rings[0]
    for hole in rings[1:]:
        out = out.Difference(hole)
    return out


def main():
    paraquad, out, gulf, domain = sys.argv[1:]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    w, s, e, n = (float(t) for t in domain.split(","))
    opener = gzip.open if gulf.endswith(".gz") else open
    src = json.load(opener(gulf))
    water = ogr.CreateGeometryFromJson(json.dumps(src["features"][0]["geometry"]))
    pad = 0.25 * max(e - w, n - s)
    land = box(w - pad, s - pad, e + pad, n + pad).Difference(water)
    (out / "land.geojson").write_text(json.dumps({
        "type": "FeatureCollection",
        "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::6372"}},
        "features": [{"type": "Feature", "properties": {"source": "tests/tools/domain_from_land.py"},
                      "geometry": json.loads(land.ExportToJson())}]}))
    expected = box(w, s, e, n).Intersection(water)
    if expected.GetGeometryName() == "MULTIPOLYGON":
        pieces = [expected.GetGeometryRef(i).Clone() for i in range(expected.GetGeometryCount())]
        expected = max(pieces, key=lambda p: p.GetArea())
    subprocess.run([paraquad, "info", str(out / "land.geojson"), "--domain", domain,
                    "-o", str(out / "water.poly")], check=True, stdout=subprocess.DEVNULL)
    xy, segments = read_poly(out / "water.poly")
    got = polygon_of(xy, segments)
    area, want = got.GetArea(), expected.GetArea()
    check(abs(area - want) <= 1e-9 * want, f"area {area!r}, GEOS {want!r}")
    sym = got.SymDifference(expected).GetArea()
    check(sym <= 1e-9 * want, f"symmetric difference {sym:.6g} ({sym / want:.3g} of the area)")

    def side_of(p, q):
        for k, (i, v) in enumerate(((0, w), (0, e), (1, s), (1, n))):
            if p[i] == v and q[i] == v:
                return k
        return None

    open_length = 0.0
    for a, b, marker in segments:
        p, q = xy[a], xy[b]
        on_side = side_of(p, q) is not None
        if marker == 2:
            check(on_side, f"open segment {p}-{q} not on a side of the box")
            open_length += ((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5
        else:
            check(not on_side, f"segment {p}-{q} (marker {marker}) on a side of the box")
    boundary_in_water = box(w, s, e, n).GetBoundary().Intersection(expected).Length()
    check(abs(open_length - boundary_in_water) <= 1e-6 * boundary_in_water,
          f"open length {open_length:.10g}, the box's boundary in the water {boundary_in_water:.10g}")
    print(f"{len(segments)} segments, area {area:.10g} (GEOS {want:.10g}), symmetric "
          f"difference {sym:.3g}; open length {open_length:.10g} (GEOS {boundary_in_water:.10g})")

    report = json.loads(subprocess.run(
        [paraquad, "mesh", str(out / "land.geojson"), "--domain", domain, "--size", "10000",
         "-k", "4", "-o", str(out / "water.gr3"), "--report", "-"],
        check=True, capture_output=True, text=True).stdout)
    b = report["output"]["boundary"]
    check(b["open_segments"] >= 1 and b["open_edges"] >= 1, f"the model grid's boundary: {b}")
    print(f"mesh: {report['mesh']['n_quads']} quads, boundary {b}")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures[:20]))
        return 1
    print("the water from land and domain is the bundled water inside the box")
    return 0


if __name__ == "__main__":
    sys.exit(main())
