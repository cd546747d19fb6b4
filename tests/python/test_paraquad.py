"""The Python module paraquad (issue 23), run by ctest as Python.Pytest with PYTHONPATH at
build/<preset>/python, PARAQUAD_BINARY (the command line) and PARAQUAD_TESTS_ROOT."""

import json
import os
import subprocess
import threading
import time

import meshio
import numpy as np
import pytest

import paraquad

BINARY = os.environ.get("PARAQUAD_BINARY", "build/release/paraquad")
TESTS = os.environ.get("PARAQUAD_TESTS_ROOT", os.path.join(os.path.dirname(__file__), ".."))

PLATE = [np.array([[0, 0], [100, 0], [100, 60], [0, 60]], dtype=float),
         np.array([[40, 20], [40, 40], [60, 40], [60, 20]], dtype=float)]


def signed_areas(points, quads):
    """Twice the signed area of every quad (positive: counter-clockwise)."""
    p = points[quads]
    x, y = p[..., 0], p[..., 1]
    return np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)


def test_mesh_from_numpy_rings_is_valid_and_counter_clockwise():
    for method in ("none", "cvt-gp"):
        m = paraquad.mesh(PLATE, size=4, k=4, method=method)
        assert m.points.dtype == np.float64 and m.points.shape[1] == 2
        assert m.quads.dtype == np.int64 and m.quads.shape[1] == 4
        assert m.part.dtype == np.int32 and len(m.part) == len(m.quads)
        assert m.report["mesh"]["valid"] is True
        assert np.all(signed_areas(m.points, m.quads) > 0)
        # The mesh covers the plate minus its hole: 100 × 60 − 20 × 20.
        assert abs(signed_areas(m.points, m.quads).sum() / 2 - 5600) < 1e-6
        assert m.report["input"]["n_holes"] == 1
        assert set(np.unique(m.part)) == ({0} if method == "none" else {0, 1, 2, 3})


def test_mesh_from_a_shapely_polygon_with_a_hole():
    shapely = pytest.importorskip("shapely.geometry")
    plate = shapely.Polygon([(0, 0), (100, 0), (100, 60), (0, 60)],
                            [[(40, 20), (60, 20), (60, 40), (40, 40)]])
    m = paraquad.mesh(plate, size=4, method="none")
    assert m.report["input"]["area"] == pytest.approx(plate.area, rel=1e-12)
    assert m.report["input"]["source"] == "Polygon"
    assert m.report["mesh"]["valid"] is True
    # Two disjoint plates as one MultiPolygon: two outer rings.
    two = shapely.MultiPolygon([plate, shapely.box(200, 0, 260, 40)])
    assert paraquad.mesh(two, size=4, method="none").report["input"]["n_outer_rings"] == 2


def test_mesh_from_a_file_keeps_its_crs():
    path = os.path.join(TESTS, "io", "data", "bay_epsg6372.geojson")
    region = paraquad.read(path)
    assert region.crs == "EPSG:6372" and region.n_rings >= 1
    m = paraquad.mesh(region, size=300, k=4)
    assert m.crs == "EPSG:6372"
    assert m.report["input"]["source"] == path
    assert m.report["mesh"]["valid"] is True


def test_same_bytes_and_quads_as_the_command_line(tmp_path):
    cli = tmp_path / "cli.msh"
    subprocess.run([BINARY, "mesh", "builtin:key:2000", "-k", "8", "-o", str(cli)],
                   check=True, capture_output=True)
    lib = tmp_path / "lib.msh"
    m = paraquad.mesh("builtin:key:2000", k=8, output=lib)
    assert lib.read_bytes() == cli.read_bytes()
    written = tmp_path / "written.msh"
    m.write(written)
    assert written.read_bytes() == cli.read_bytes()
    read = meshio.read(cli)
    assert np.array_equal(read.points[:, :2], m.points)
    assert np.array_equal(read.cells_dict["quad"], m.quads)
    # Whatever the number of threads.
    one = paraquad.mesh("builtin:key:2000", k=8, threads=1)
    assert np.array_equal(one.points, m.points) and np.array_equal(one.quads, m.quads)


def test_seamless_keyword_gives_the_command_lines_mesh(tmp_path):
    cli = tmp_path / "cli.msh"
    subprocess.run([BINARY, "mesh", "builtin:key:2000", "-k", "8", "--seamless", "-o", str(cli)],
                   check=True, capture_output=True)
    lib = tmp_path / "lib.msh"
    m = paraquad.mesh("builtin:key:2000", k=8, seamless=True, output=lib)
    assert lib.read_bytes() == cli.read_bytes()
    assert m.report["pipeline"]["lattice_separator_curves"] > 0


def test_to_meshio_written_and_read_back(tmp_path):
    m = paraquad.mesh(PLATE, size=5, k=2)
    path = tmp_path / "plate.vtu"
    meshio.write(path, m.to_meshio())
    back = meshio.read(path)
    assert np.array_equal(back.points[:, :2], m.points)
    assert np.array_equal(back.cells_dict["quad"], m.quads)
    assert np.array_equal(back.cell_data["part"][0], m.part)


def test_arrays_are_read_only_views_without_copies():
    m = paraquad.mesh(PLATE, size=5, method="none")
    for a in (m.points, m.quads, m.part, m.point_tag):
        assert not a.flags.owndata and not a.flags.writeable
    assert m.points.base is not None
    assert np.array_equal(m.points, m._native.points)
    assert np.shares_memory(m._native.points, m._native.points)


def test_bad_regions_raise_naming_the_ring_and_vertex(tmp_path):
    bow_tie = [[0, 0], [10, 10], [10, 0], [0, 10]]
    with pytest.raises(paraquad.InvalidRegion, match=r"rings: ring 0: vertex 0 .*intersects"):
        paraquad.mesh([bow_tie])
    # The same message as the command line's for the same ring in a file.
    poly = tmp_path / "bow.poly"
    poly.write_text("4 2 0 0\n1 0 0\n2 10 10\n3 10 0\n4 0 10\n4 0\n1 1 2\n2 2 3\n3 3 4\n"
                    "4 4 1\n0\n")
    cli = subprocess.run([BINARY, "info", str(poly)], capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(paraquad.InvalidRegion) as raised:
        paraquad.read(poly)
    assert "paraquad: " + str(raised.value) == cli.stderr.strip()
    with pytest.raises(paraquad.InvalidRegion, match="ring 1 vertex 2: coordinate not finite"):
        paraquad.mesh([PLATE[0], [[40, 20], [40, 40], [np.nan, 40]]])
    with pytest.raises(paraquad.InvalidRegion, match="no such file|cannot"):
        paraquad.read(tmp_path / "missing.poly")
    # Bad options are InvalidInput (and an Error), not InvalidRegion.
    with pytest.raises(paraquad.InvalidInput, match="method") as bad:
        paraquad.mesh(PLATE, method="bogus")
    assert not isinstance(bad.value, paraquad.InvalidRegion)
    assert isinstance(bad.value, paraquad.Error)


def test_the_gil_is_released_while_meshing():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    m = paraquad.mesh("builtin:key:2000", k=8, threads=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # A thread blocked on the GIL would not tick at all while the mesh is made.
    assert len(m.quads) > 10000
    assert len(during) >= 0.3 * (end - start) / 0.005, (len(during), end - start)


def test_quality_of_hand_made_quads():
    # A 2 × 1 grid of unit squares: every scaled Jacobian 1, no interior vertex.
    points = np.array([[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]], dtype=float)
    quads = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
    q = paraquad.quality(points, quads)
    assert q["valid"] is True and q["n_quads"] == 2 and q["n_vertices"] == 6
    assert q["sj_min"] == pytest.approx(1.0) and q["sj_mean"] == pytest.approx(1.0)
    assert q["singularities"] == 0
    # The second quad clockwise: inverted, not valid.
    q = paraquad.quality(points, np.array([[0, 1, 4, 3], [1, 4, 5, 2]]))
    assert q["valid"] is False and q["inverted"] == 1
    with pytest.raises(paraquad.InvalidInput, match="quad 1 corner 2: vertex 9 out of range"):
        paraquad.quality(points, np.array([[0, 1, 4, 3], [1, 2, 9, 4]]))
    m = paraquad.mesh(PLATE, size=5, method="none")
    assert paraquad.quality(m.points, m.quads)["sj_min"] == m.report["mesh"]["sj_min"]


def test_partition_cuts_the_region_into_k_connected_parts(tmp_path):
    p = paraquad.partition("builtin:key", k=4, output=tmp_path / "parts.geojson")
    assert p.report["partition"]["k"] == 4 and p.report["partition"]["connected"] is True
    assert sorted({part for part, _ in p.polygons}) == [0, 1, 2, 3]

    def area(ring):
        x, y = ring[:, 0], ring[:, 1]
        return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)

    total = sum(area(r) for _, rings in p.polygons for r in rings)
    assert total == pytest.approx(paraquad.read("builtin:key").area, rel=1e-9)
    assert json.loads((tmp_path / "parts.geojson").read_text())["type"] == "FeatureCollection"


def test_read_mesh_and_graded_options(tmp_path):
    m = paraquad.mesh("builtin:key", size_min=2, size_max=20, k=4, grade=0.3)
    assert m.report["params"]["grade"] == 0.3
    assert m.report["sizing"]["h_min"] == pytest.approx(2)
    path = tmp_path / "key.msh"
    m.write(path)
    back = paraquad.read_mesh(path)
    assert np.array_equal(back.points, m.points) and np.array_equal(back.quads, m.quads)


@pytest.mark.parametrize("extension", [".msh", ".vtu", ".gr3", ".14", ".2dm", ".nc"])
def test_write_gives_the_command_lines_bytes_in_every_format(tmp_path, extension):
    cli = tmp_path / ("cli" + extension)
    subprocess.run([BINARY, "mesh", "builtin:key", "-k", "4", "--size", "8", "-o", str(cli)],
                   check=True, capture_output=True)
    m = paraquad.mesh("builtin:key", k=4, size=8)
    lib = tmp_path / ("lib" + extension)
    m.write(lib)
    assert lib.read_bytes() == cli.read_bytes()
    assert m.report["fidelity"]["boundary_vertices_off_input"] == 0
    with pytest.raises(paraquad.InvalidInput, match="extension|format"):
        m.write(tmp_path / "mesh.unknown")
    assert not (tmp_path / "mesh.unknown").exists()
