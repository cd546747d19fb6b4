"""paraquad: parallel all-quadrilateral meshing of large 2D regions.

    import paraquad
    m = paraquad.mesh("builtin:key", size=2.0, k=16)
    m.points, m.quads, m.part        # numpy arrays (no copies)
    m.report["mesh"]["sj_min"]       # the command line's --report
    m.write("key.msh"); m.to_meshio()

A region is a path (Triangle .poly, GeoJSON, any OGR format), a ``builtin:`` name, a
list of rings (N×2 arrays; holes follow from nesting), any object with
``__geo_interface__`` (a shapely Polygon or MultiPolygon, a GeoJSON-like Feature), or a
:class:`Region`. Options are the command line's (docs/OPTIONS.md): ``grade=0.1`` is
``--grade 0.1``, ``keep_features=True`` is ``--keep-features``. The same options give the
same mesh as the command line, bitwise. Meshing releases the GIL.

Speed: start Python with GLIBC_TUNABLES=glibc.malloc.hugetlb=1 (as the command line starts
itself) for the command line's speed on large meshes (docs/API.md).
"""

import json
import os

import numpy as np

from ._paraquad import Error, InvalidInput, InvalidRegion, Region, __version__
from . import _paraquad

__all__ = ["Error", "InvalidInput", "InvalidRegion", "Region", "Mesh", "Partition",
           "mesh", "partition", "quality", "read", "read_mesh", "__version__"]


def _rings_of_geo(geo):
    """The rings of a GeoJSON-like mapping (Polygon, MultiPolygon, Feature, collection)."""
    kind = geo.get("type")
    if kind == "Feature":
        return _rings_of_geo(geo["geometry"])
    if kind == "FeatureCollection":
        return [r for f in geo["features"] for r in _rings_of_geo(f)]
    if kind == "GeometryCollection":
        return [r for g in geo["geometries"] for r in _rings_of_geo(g)]
    if kind == "Polygon":
        return [np.asarray(r, dtype=np.float64)[:, :2] for r in geo["coordinates"]]
    if kind == "MultiPolygon":
        return [np.asarray(r, dtype=np.float64)[:, :2]
                for polygon in geo["coordinates"] for r in polygon]
    raise InvalidRegion(f"__geo_interface__ of type {kind!r}: a region needs polygons")


def _region(region, layer="", crs="", name=None):
    """Any accepted region argument as a validated Region."""
    if isinstance(region, Region):
        return region
    if isinstance(region, (str, os.PathLike)):
        return _paraquad.read_region(os.fspath(region), layer or "", crs or "")
    if hasattr(region, "__geo_interface__"):
        rings = _rings_of_geo(region.__geo_interface__)
        return _paraquad.region_from_rings(rings, name or type(region).__name__, crs or "")
    if isinstance(region, dict) and "type" in region:
        return _paraquad.region_from_rings(_rings_of_geo(region), name or "geojson", crs or "")
    try:
        rings = [np.asarray(r, dtype=np.float64) for r in region]
    except (TypeError, ValueError) as e:
        raise InvalidRegion(f"not a region: {e}") from None
    return _paraquad.region_from_rings(rings, name or "rings", crs or "")


def _arguments(options):
    """Keyword options as command-line arguments: a_b=v is --a-b v, a flag True is --a-b."""
    args = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            args += [flag, ",".join(repr(float(v)) if isinstance(v, float) else str(v)
                                    for v in value)]
        else:
            args += [flag, repr(value) if isinstance(value, float) else str(value)]
    return args


def read(path, layer=None, crs=None):
    """Reads and validates a region file (or a builtin: name); raises InvalidRegion."""
    return _region(os.fspath(path), layer, crs)


class Mesh:
    """An all-quadrilateral mesh: ``points`` (N×2 float64), ``quads`` (M×4 int64, counter-
    clockwise), ``part`` (M int32), ``point_tag`` (N int32: 0 inside, else the boundary
    tag), ``report`` (the JSON report as a dict), ``crs``. The arrays are read-only views
    of the library's memory."""

    def __init__(self, native):
        self._native = native
        self.points = self._frozen(native.points)
        self.quads = self._frozen(native.quads)
        self.part = self._frozen(native.part)
        self.point_tag = self._frozen(native.point_tag)
        self.crs = native.crs
        self._report = None

    @staticmethod
    def _frozen(array):
        array.setflags(write=False)
        return array

    @property
    def report(self):
        if self._report is None:
            text = self._native.report_json
            self._report = json.loads(text) if text else {}
        return self._report

    def write(self, path):
        """Writes the mesh; the format follows the extension (.msh, .vtu, .gr3, .14, .2dm,
        .nc), as for the command line's -o."""
        self._native.write(os.fspath(path))

    def to_meshio(self):
        """The mesh as a meshio.Mesh (points with z = 0, one "quad" block, the part of each
        quad as cell data "part")."""
        import meshio
        points = np.column_stack([self.points, np.zeros(len(self.points))])
        return meshio.Mesh(points, [("quad", np.asarray(self.quads))],
                           cell_data={"part": [np.asarray(self.part)]},
                           point_data={"tag": np.asarray(self.point_tag)})

    def __repr__(self):
        return f"<paraquad.Mesh: {len(self.points)} points, {len(self.quads)} quads>"


class Partition:
    """The parts of a region: ``polygons`` (a list of (part, [rings]), outer ring first) and
    ``report`` (the command line's --report, as a dict)."""

    def __init__(self, polygons, report_json):
        self.polygons = polygons
        self.report = json.loads(report_json)

    def __repr__(self):
        k = self.report.get("partition", {}).get("k")
        return f"<paraquad.Partition: {k} parts, {len(self.polygons)} polygons>"


def mesh(region, size=None, k=16, method="cvt-gp", threads=0, seed=0, size_min=None,
         size_max=None, output=None, report=None, layer=None, crs=None, **options):
    """Meshes ``region`` as ``paraquad mesh`` does and returns a :class:`Mesh`.

    ``output`` and ``report`` write the command line's files; any other option of the
    command line is a keyword (``grade=0.1``, ``keep_features=True``, ``open_marker=2``).
    Raises InvalidRegion, InvalidInput or Error with the command line's messages."""
    native = _paraquad.mesh(_region(region, layer, crs), method, int(k), float(size or 0),
                            float(size_min or 0), float(size_max or 0), int(threads),
                            int(seed), os.fspath(output) if output else "",
                            os.fspath(report) if report else "", _arguments(options))
    return Mesh(native)


def partition(region, k=16, method="cvt-gp", size=None, threads=0, seed=0, output=None,
              layer=None, crs=None, **options):
    """Cuts ``region`` into ``k`` parts as ``paraquad partition`` does; returns a
    :class:`Partition`. Further options as for :func:`mesh` (``cells=8000``)."""
    polygons, report_json = _paraquad.partition(
        _region(region, layer, crs), method, int(k), float(size or 0), int(threads), int(seed),
        os.fspath(output) if output else "", _arguments(options))
    return Partition(polygons, report_json)


def quality(points, quads):
    """The validity and quality figures (SPEC §2) of a quad mesh given as arrays, as the
    report's "mesh" block (a dict: valid, sj_mean, sj_min, singularities, ...)."""
    return json.loads(_paraquad.quality(points, quads))


def read_mesh(path):
    """Reads a quad mesh from a Gmsh .msh file (2.2 or 4.1)."""
    return Mesh(_paraquad.read_mesh(os.fspath(path)))
