#!/usr/bin/env python3
"""The coastal model grids paraquad writes, read by an implementation of their own (numpy),
against the Gmsh MSH file of the same run read by meshio:

  model_grids.py PARAQUAD OUTDIR REGION [mesh options...] [--open-marker M ...]

meshes REGION into OUTDIR/m.msh, m.gr3, m.14 and m.2dm with the same options and checks:
  - the same nodes (bitwise) and, in .gr3 and .2dm, the same quads as the .msh;
  - every element counter-clockwise (positive area), fort.14's two triangles per quad
    covering it (same area) and sharing its shorter diagonal;
  - the land boundaries: every boundary edge of the mesh (an edge of one element only)
    exactly once, along consecutive nodes of one segment, domain on the left; the flag 0
    (mainland) on the loops that turn counter-clockwise, 1 (island) on the others; the
    mainland segments first; the header counts equal to what follows;
  - with --open-marker M: the open segments' edges exactly the .msh's boundary lines of
    physical tag M, the land segments' the others, each segment's ends shared with its
    neighbours along the loop;
  - fort.14's whole loops closed (first node repeated at the end), SCHISM's not;
  - .2dm: one node string per segment, a whole loop closed, its last id negative;
  - UGRID netCDF (OUTDIR/m.nc, read with netCDF4): the CF and UGRID Conventions, the
    topology variable's attributes naming variables that exist with the dimensions they
    name, start_index on every connectivity; nodes bitwise and faces equal to the .msh's;
    every edge of the quads once in the edges; face coordinates the quads' centroids;
    node_z minus the .gr3's depths; the boundary edges the mesh's boundary edges, each once,
    as chains segment by segment with the .gr3's segments' nodes and types (2 open, else
    the flag); with a CRS, the grid-mapping variable (crs_wkt, EPSG code) named by node_z;
  - with --output-crs C: every file in C (the checks above hold there), and the .msh's nodes
    those of the same run without --output-crs transformed to C by GDAL's osr (python3-gdal)
    within 1e-9 of a degree (or metre);
  - the same node depths in the three files (with --depth, not all zero), and (with
    --depth) the same in the .msh's node data and in OUTDIR/m.vtu's point data "depth", as
    meshio reads them.
Exit 0 when all hold, else 1 with the reasons.
"""
import subprocess
import sys
from collections import Counter
from pathlib import Path

import meshio
import netCDF4
import numpy as np

failures = []
depths = {}  # per file: the node depths read


def check(cond, what):
    if not cond:
        failures.append(what)


def read_gr3_like(path, nodes_per_element):
    lines = Path(path).read_text().splitlines()
    ne, np_ = (int(t) for t in lines[1].split()[:2])
    xy = np.array([[float(t) for t in lines[2 + i].split()[1:3]] for i in range(np_)])
    depths[path] = np.array([float(lines[2 + i].split()[3]) for i in range(np_)])
    ids = [int(lines[2 + i].split()[0]) for i in range(np_)]
    check(ids == list(range(1, np_ + 1)), f"{path}: node ids not 1..NP")
    elements = []
    for j in range(ne):
        t = lines[2 + np_ + j].split()
        check(int(t[0]) == j + 1 and int(t[1]) == nodes_per_element,
              f"{path}: element line {j + 1} is '{lines[2 + np_ + j]}'")
        elements.append([int(x) - 1 for x in t[2:2 + nodes_per_element]])
    at = 2 + np_ + ne
    counts = lambda k: int(lines[k].split()[0])  # noqa: E731
    nope, neta = counts(at), counts(at + 1)
    open_segments = []
    k = at + 2
    for _ in range(nope):
        n = int(lines[k].split()[0])
        open_segments.append([int(lines[k + 1 + i].split()[0]) - 1 for i in range(n)])
        k += 1 + n
    check(sum(len(s) for s in open_segments) == neta, f"{path}: NETA {neta} is not the total")
    nbou, nvel = counts(k), counts(k + 1)
    segments = []
    k += 2
    for _ in range(nbou):
        n, flag = (int(t) for t in lines[k].split()[:2])
        segments.append((flag, [int(lines[k + 1 + i].split()[0]) - 1 for i in range(n)]))
        k += 1 + n
    check(k == len(lines), f"{path}: {len(lines) - k} lines after the land boundaries")
    check(sum(len(s) for _, s in segments) == nvel, f"{path}: NVEL {nvel} is not the total")
    return xy, np.array(elements, dtype=np.int64), segments, open_segments


def read_2dm(path):
    nodes, quads, strings, current = {}, {}, [], []
    for line in Path(path).read_text().splitlines():
        t = line.split()
        if not t:
            continue
        if t[0] == "ND":
            nodes[int(t[1])] = (float(t[2]), float(t[3]), float(t[4]))
        elif t[0] == "E4Q":
            quads[int(t[1])] = [int(x) - 1 for x in t[2:6]]
        elif t[0] == "NS":
            for x in t[1:]:
                current.append(abs(int(x)) - 1)
                if int(x) < 0:
                    strings.append(current)
                    current = []
    check(not current, f"{path}: a node string without its negative end")
    xyz = np.array([nodes[i] for i in range(1, len(nodes) + 1)])
    depths[path] = xyz[:, 2]
    xy = xyz[:, :2]
    return xy, np.array([quads[i] for i in range(1, len(quads) + 1)], dtype=np.int64), strings


def twice_area(xy, ring):
    p = xy[ring]
    q = np.roll(p, -1, axis=0)
    return float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))


def boundary_edges(elements):
    """The directed edges of exactly one element (their element's orientation)."""
    count = Counter()
    directed = []
    for e in elements:
        for i in range(len(e)):
            a, b = int(e[i]), int(e[(i + 1) % len(e)])
            count[(min(a, b), max(a, b))] += 1
            directed.append((a, b))
    return Counter(d for d in directed if count[(min(d), max(d))] == 1)


def segment_edges(nodes, closed, closed_repeat):
    """The directed edges along a segment (a whole loop closed back to its start)."""
    if closed and closed_repeat:
        nodes = nodes[:-1]
    edges = [(nodes[i], nodes[i + 1]) for i in range(len(nodes) - 1)]
    if closed:
        edges.append((nodes[-1], nodes[0]))
    return edges


def check_segments(name, xy, elements, segments, closed_repeat, open_segments=(), open_edges=None):
    """segments: (flag, nodes) land segments; a segment is a whole loop when the boundary
    comes back from its last node to its first (no open segment ends there)."""
    want = boundary_edges(elements)
    got = Counter()
    seen_island = False
    ends = Counter()
    for nodes in open_segments:
        ends[nodes[0]] += 1
        ends[nodes[-1]] += 1
    got_open = Counter()
    for nodes in open_segments:
        for e in segment_edges(nodes, False, closed_repeat):
            got[e] += 1
            got_open[e] += 1
    for flag, nodes in segments:
        closed = ends[nodes[0]] == 0
        if closed and closed_repeat:
            check(nodes[0] == nodes[-1], f"{name}: a whole loop is not closed by its first node")
        edges = segment_edges(nodes, closed, closed_repeat)
        for e in edges:
            got[e] += 1
        if closed:
            area = twice_area(xy, [a for a, _ in edges])
            check(flag == (1 if area < 0 else 0),
                  f"{name}: flag {flag} on a loop of signed area {area / 2:.6g}")
        else:
            check(ends[nodes[0]] > 0 and ends[nodes[-1]] > 0,
                  f"{name}: a land segment's ends are not an open segment's")
        check(not (seen_island and flag == 0), f"{name}: a mainland segment after an island")
        seen_island |= flag == 1
    check(got == want, f"{name}: the segments' edges are not the mesh's boundary edges "
          f"({sum((got - want).values())} extra, {sum((want - got).values())} missing)")
    if open_edges is not None:
        check(got_open == open_edges, f"{name}: the open segments are not the edges of the "
              f"open marker ({sum(got_open.values())} against {sum(open_edges.values())})")


def check_ugrid(path, ref_xy, ref_quads, depth, segments, opens):
    """The UGRID-1.0 file against the .msh (nodes, quads) and the .gr3 (depths, segments)."""
    ds = netCDF4.Dataset(path)
    conventions = ds.getncattr("Conventions")
    check("UGRID-1.0" in conventions and "CF-" in conventions, f"nc: Conventions '{conventions}'")
    topologies = [v for v in ds.variables.values()
                  if "cf_role" in v.ncattrs() and v.getncattr("cf_role") == "mesh_topology"]
    check(len(topologies) == 1, f"nc: {len(topologies)} mesh_topology variables")
    if len(topologies) != 1:
        return
    mesh = topologies[0]
    att = {a: mesh.getncattr(a) for a in mesh.ncattrs()}
    check(att.get("topology_dimension") == 2, "nc: topology_dimension is not 2")
    check(mesh.name == "mesh2d", f"nc: the topology is '{mesh.name}', not Delft3D-FM's mesh2d")
    for key in ("node_coordinates", "face_node_connectivity", "edge_node_connectivity",
                "face_coordinates", "boundary_node_connectivity"):
        check(key in att, f"nc: the topology has no {key}")
        for name in att.get(key, "").split():
            check(name in ds.variables, f"nc: {key} names '{name}', not in the file")
    for key in ("node_dimension", "face_dimension", "edge_dimension", "max_face_nodes_dimension"):
        check(att.get(key) in ds.dimensions, f"nc: {key} '{att.get(key)}' is not a dimension")
    if failures:
        return
    var = ds.variables
    nx, ny = (var[n][:].data for n in att["node_coordinates"].split())
    check(np.array_equal(np.column_stack([nx, ny]), ref_xy), "nc: nodes differ from the .msh's")
    check(var[att["node_coordinates"].split()[0]].dimensions == (att["node_dimension"],),
          "nc: node coordinates not on the node dimension")

    def ids(name, role):
        v = var[name]
        check(v.getncattr("cf_role") == role, f"nc: {name} cf_role is not {role}")
        check("start_index" in v.ncattrs(), f"nc: {name} has no start_index")
        return v[:].data.astype(np.int64) - int(v.getncattr("start_index"))

    faces = ids(att["face_node_connectivity"], "face_node_connectivity")
    check(var[att["face_node_connectivity"]].dimensions ==
          (att["face_dimension"], att["max_face_nodes_dimension"]), "nc: faces' dimensions")
    check(np.array_equal(faces, ref_quads), "nc: faces differ from the .msh's quads")
    edges = ids(att["edge_node_connectivity"], "edge_node_connectivity")
    want = Counter()
    for q in ref_quads:
        for i in range(4):
            a, b = int(q[i]), int(q[(i + 1) % 4])
            want[(min(a, b), max(a, b))] = 1
    got = Counter((min(a, b), max(a, b)) for a, b in edges)
    check(got == want, f"nc: {len(edges)} edges, not the quads' {len(want)} edges once each")
    fx, fy = (var[n][:].data for n in att["face_coordinates"].split())
    origin = ref_xy[ref_quads[:, 0]][:, None, :]
    p = ref_xy[ref_quads] - origin  # faces x 4 x 2, about the first corner (no cancellation)
    q = np.roll(p, -1, axis=1)
    cross = p[:, :, 0] * q[:, :, 1] - q[:, :, 0] * p[:, :, 1]
    area = cross.sum(axis=1) / 2
    cx = origin[:, 0, 0] + ((p[:, :, 0] + q[:, :, 0]) * cross).sum(axis=1) / (6 * area)
    cy = origin[:, 0, 1] + ((p[:, :, 1] + q[:, :, 1]) * cross).sum(axis=1) / (6 * area)
    scale = np.abs(ref_xy).max() + 1
    check(np.abs(fx - cx).max() <= 1e-9 * scale and np.abs(fy - cy).max() <= 1e-9 * scale,
          "nc: face coordinates are not the quads' centroids")
    z = var["mesh2d_node_z"]
    check(np.array_equal(-z[:].data, depth), "nc: mesh2d_node_z is not minus the .gr3's depths")
    check(z.getncattr("positive") == "up", "nc: mesh2d_node_z not positive up")
    # Boundary: the mesh's boundary edges once each, chains segment by segment.
    bnd = ids(att["boundary_node_connectivity"], "boundary_node_connectivity")
    btype = var["mesh2d_boundary_type"][:].data
    bseg = var["mesh2d_boundary_segment"][:].data
    check(Counter(map(tuple, bnd.tolist())) == boundary_edges(ref_quads),
          "nc: the boundary edges are not the mesh's boundary edges once each")
    gr3 = [(2, nodes) for nodes in opens] + list(segments)
    check(bseg.max() == len(gr3) and np.all(np.diff(bseg) >= 0),
          f"nc: segments 1..{bseg.max()} (not in order, or not the .gr3's {len(gr3)})")
    for s, (kind, nodes) in enumerate(gr3, start=1):
        rows = np.nonzero(bseg == s)[0]
        chain = bnd[rows]
        check(np.all(chain[1:, 0] == chain[:-1, 1]), f"nc: segment {s} is not a chain")
        check(np.all(btype[rows] == kind), f"nc: segment {s} type {set(btype[rows])}, not {kind}")
        starts = list(chain[:, 0])
        whole = chain[-1, 1] == chain[0, 0]
        check((starts if whole else starts + [chain[-1, 1]]) == list(nodes),
              f"nc: segment {s}'s nodes are not the .gr3's")
    mapping = z.getncattr("grid_mapping") if "grid_mapping" in z.ncattrs() else None
    if mapping is not None:
        g = var[mapping]
        check("crs_wkt" in g.ncattrs() and "grid_mapping_name" in g.ncattrs(),
              f"nc: grid mapping {mapping} without crs_wkt or grid_mapping_name")
        print(f"  nc CRS {g.getncattr('EPSG_code') if 'EPSG_code' in g.ncattrs() else '?'}")
    print(f"  nc: {len(faces)} faces, {len(edges)} edges, {len(bnd)} boundary edges")


def check_output_crs(paraquad, out, region, options, ref_xy):
    """The nodes written in --output-crs against the run without it, transformed by osr."""
    from osgeo import osr
    at = options.index("--output-crs")
    target = options[at + 1]
    native_options = options[:at] + options[at + 2:]
    report = out / "native.json"
    subprocess.run([paraquad, "mesh", region, *native_options, "-o", str(out / "native.msh"),
                    "--report", str(report)], check=True, stdout=subprocess.DEVNULL)
    import json
    source_crs = json.loads(report.read_text())["input"]["crs"]
    native = meshio.read(out / "native.msh").points[:, :2]
    src, dst = osr.SpatialReference(), osr.SpatialReference()
    src.SetFromUserInput(source_crs)
    dst.SetFromUserInput(target)
    for s in (src, dst):
        s.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    ct = osr.CoordinateTransformation(src, dst)
    want = np.array([ct.TransformPoint(float(x), float(y))[:2] for x, y in native])
    check(len(want) == len(ref_xy), "output-crs: not the native run's node count")
    if len(want) == len(ref_xy):
        err = np.abs(want - ref_xy).max()
        check(err <= 1e-9, f"output-crs: nodes {err:.3g} from osr's transformation of the native run")
        print(f"  --output-crs {target}: nodes within {err:.3g} of osr's ({source_crs} to {target})")


def main():
    paraquad, out, region, *options = sys.argv[1:]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with_depth = "--depth" in options
    for ext in ("msh", "gr3", "14", "2dm", "nc") + (("vtu",) if with_depth else ()):
        subprocess.run([paraquad, "mesh", region, *options, "-o", str(out / f"m.{ext}")],
                       check=True, stdout=subprocess.DEVNULL)
    ref = meshio.read(out / "m.msh")
    ref_xy = ref.points[:, :2]
    ref_quads = ref.get_cells_type("quad")
    open_edges = None
    if "--open-marker" in options:
        marker = int(options[options.index("--open-marker") + 1])
        lines_ = ref.get_cells_type("line")
        tags = ref.get_cell_data("gmsh:physical", "line")
        open_edges = Counter((int(a), int(b)) for (a, b), t in zip(lines_, tags) if t == marker)
        check(len(open_edges) > 0, "no boundary line of the open marker in the .msh")
    print(f"{region}: {len(ref_xy)} nodes, {len(ref_quads)} quads")

    xy, quads, segments, opens = read_gr3_like(out / "m.gr3", 4)
    check(np.array_equal(xy, ref_xy), "gr3: nodes differ from the .msh's")
    check(np.array_equal(quads, ref_quads), "gr3: quads differ from the .msh's")
    areas = [twice_area(xy, q) for q in quads]
    check(min(areas) > 0, "gr3: an element is not counter-clockwise")
    check_segments("gr3", xy, quads, segments, False, opens, open_edges)
    n_segments = len(segments) + len(opens)

    xy14, tris, segments14, opens14 = read_gr3_like(out / "m.14", 3)
    check(np.array_equal(xy14, ref_xy), "fort.14: nodes differ")
    check(len(tris) == 2 * len(ref_quads), "fort.14: not two triangles per quad")
    tri_areas = np.array([twice_area(xy14, t) for t in tris])
    check(tri_areas.min() > 0, "fort.14: a triangle is not counter-clockwise")
    for q, quad in enumerate(ref_quads):
        t0, t1 = set(tris[2 * q]), set(tris[2 * q + 1])
        check(t0 | t1 == set(quad), f"fort.14: triangles {2 * q + 1}, {2 * q + 2} are not quad {q + 1}")
        shared = t0 & t1
        p = xy14[quad]
        u, w = p[2] - p[0], p[3] - p[1]
        d02, d13 = u[0] * u[0] + u[1] * u[1], w[0] * w[0] + w[1] * w[1]
        want = {quad[1], quad[3]} if d13 < d02 else {quad[0], quad[2]}
        tie = abs(d13 - d02) <= 1e-12 * max(d13, d02)  # either diagonal is the shorter
        check(shared == want or (tie and shared in ({quad[1], quad[3]}, {quad[0], quad[2]})),
              f"fort.14: quad {q + 1} not split along its shorter diagonal "
              f"(squared {d02!r} and {d13!r})")
        check(abs(tri_areas[2 * q] + tri_areas[2 * q + 1] - twice_area(xy14, quad))
              <= 1e-9 * abs(twice_area(xy14, quad)), f"fort.14: quad {q + 1} area")
        if len(failures) > 20:
            break
    check_segments("fort.14", xy14, tris, segments14, True, opens14, open_edges)
    check(len(segments14) + len(opens14) == n_segments, "fort.14: not the .gr3's segments")

    xy2, quads2, strings = read_2dm(out / "m.2dm")
    check(np.array_equal(xy2, ref_xy), "2dm: nodes differ")
    check(np.array_equal(quads2, ref_quads), "2dm: quads differ")
    d = list(depths.values())
    check(all(np.array_equal(d[0], x) for x in d[1:]), "the three files' node depths differ")
    check(len(strings) == n_segments, f"2dm: {len(strings)} node strings for {n_segments} segments")
    # Node strings carry no type: each is a whole loop (closed) or a run; all together they
    # cover every boundary edge once.
    got = Counter()
    for st in strings:
        for e in segment_edges(st, st[0] == st[-1], True):
            got[e] += 1
    check(got == boundary_edges(quads2), "2dm: the node strings are not the boundary edges")
    check_ugrid(out / "m.nc", ref_xy, ref_quads, d[0], segments, opens)
    if "--output-crs" in options:
        check_output_crs(paraquad, out, region, options, ref_xy)
    if with_depth:
        check(np.any(d[0] != 0), "--depth given, yet every depth is 0")
        # The same depths as node data (.msh) and point data (.vtu), read by meshio.
        for name, mesh in (("msh", ref), ("vtu", meshio.read(out / "m.vtu"))):
            got = mesh.point_data.get("depth")
            check(got is not None, f"{name}: no node depths")
            if got is not None:
                check(np.array_equal(got.ravel(), d[0]), f"{name}: node depths differ from the gr3's")
    else:
        check("depth" not in ref.point_data, "msh: node depths without --depth")
    print(f"  depths {d[0].min():.6g} to {d[0].max():.6g}")
    print(f"  {len(opens)} open, {len(segments)} land segments "
          f"({sum(f == 1 for f, _ in segments)} islands), {len(tris)} fort.14 triangles")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures[:20]))
        return 1
    print("all model grids agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
