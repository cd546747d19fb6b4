// _paraquad: the pybind11 binding of the library API (include/paraquad). The Python
// package (python/paraquad/__init__.py) turns its inputs (paths, rings, shapely objects)
// into these calls and wraps the results.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <paraquad/paraquad.hpp>

namespace py = pybind11;

namespace {

/// An N×2 float64 array as a ring.
paraquad::Ring ring_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw paraquad::InvalidRegion("a ring must be an N×2 array of x, y");
  paraquad::Ring ring(static_cast<std::size_t>(a.shape(0)));
  const auto v = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) ring[i] = {v(i, 0), v(i, 1)};
  return ring;
}

py::array_t<double> array_of(const paraquad::Ring& ring) {
  py::array_t<double> a({static_cast<py::ssize_t>(ring.size()), py::ssize_t{2}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < ring.size(); ++i) v(i, 0) = ring[i][0], v(i, 1) = ring[i][1];
  return a;
}

/// A view of `n` rows of `columns` values at `data`, kept alive by `owner` (no copy).
template <typename T>
py::array_t<T> view(const T* data, std::int64_t n, std::int64_t columns, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n)};
  if (columns > 1) shape.push_back(static_cast<py::ssize_t>(columns));
  if (n == 0) return py::array_t<T>(shape);
  return py::array_t<T>(shape, data, owner);
}

}  // namespace

PYBIND11_MODULE(_paraquad, m) {
  m.doc() = "paraquad's library API (use the paraquad package, not this module)";
  m.attr("__version__") = paraquad::version();
  // Translators run last registered first: the derived errors after their bases.
  static py::exception<paraquad::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<paraquad::InvalidInput> invalid_input(m, "InvalidInput", error.ptr());
  static py::exception<paraquad::InvalidRegion> invalid_region(m, "InvalidRegion",
                                                               invalid_input.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const paraquad::InvalidRegion& e) {
      invalid_region(e.what());
    } catch (const paraquad::InvalidInput& e) {
      invalid_input(e.what());
    } catch (const paraquad::Error& e) {
      error(e.what());
    }
  });

  py::class_<paraquad::Region>(m, "Region")
      .def_property_readonly("n_rings", &paraquad::Region::n_rings)
      .def_property_readonly("n_segments", &paraquad::Region::n_segments)
      .def_property_readonly("area", &paraquad::Region::area)
      .def_property_readonly("source", &paraquad::Region::source)
      .def_property_readonly("crs", &paraquad::Region::crs)
      .def("ring", [](const paraquad::Region& r, std::int64_t i) { return array_of(r.ring(i)); })
      .def("is_hole", &paraquad::Region::is_hole);

  m.def(
      "read_region",
      [](const std::string& path, const std::string& layer, const std::string& crs) {
        return paraquad::read_region(path, {layer, crs});
      },
      py::arg("path"), py::arg("layer") = "", py::arg("crs") = "",
      py::call_guard<py::gil_scoped_release>());
  m.def(
      "region_from_rings",
      [](const std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>>& rings,
         const std::string& name, const std::string& crs) {
        std::vector<paraquad::Ring> converted;
        for (const auto& r : rings) converted.push_back(ring_of(r));
        py::gil_scoped_release release;
        return paraquad::region_from_rings(converted, name, crs);
      },
      py::arg("rings"), py::arg("name") = "rings", py::arg("crs") = "");

  py::class_<paraquad::Mesh>(m, "Mesh")
      .def_property_readonly("n_points", &paraquad::Mesh::n_points)
      .def_property_readonly("n_quads", &paraquad::Mesh::n_quads)
      .def_property_readonly("points",
                             [](py::object self) {
                               const auto& mesh = self.cast<const paraquad::Mesh&>();
                               return view(mesh.points(), mesh.n_points(), 2, self);
                             })
      .def_property_readonly("quads",
                             [](py::object self) {
                               const auto& mesh = self.cast<const paraquad::Mesh&>();
                               return view(mesh.quads(), mesh.n_quads(), 4, self);
                             })
      .def_property_readonly("part",
                             [](py::object self) {
                               const auto& mesh = self.cast<const paraquad::Mesh&>();
                               return view(mesh.part(), mesh.n_quads(), 1, self);
                             })
      .def_property_readonly("point_tag",
                             [](py::object self) {
                               const auto& mesh = self.cast<const paraquad::Mesh&>();
                               return view(mesh.point_tag(), mesh.n_points(), 1, self);
                             })
      .def_property_readonly("report_json", &paraquad::Mesh::report_json)
      .def_property_readonly("crs", &paraquad::Mesh::crs)
      .def("write", &paraquad::Mesh::write, py::arg("path"),
           py::call_guard<py::gil_scoped_release>());

  m.def(
      "mesh",
      [](const paraquad::Region& region, const std::string& method, int k, double size,
         double size_min, double size_max, int threads, std::uint64_t seed,
         const std::string& output, const std::string& report,
         const std::vector<std::string>& arguments) {
        paraquad::MeshOptions o;
        o.method = method, o.k = k, o.size = size, o.size_min = size_min, o.size_max = size_max;
        o.threads = threads, o.seed = seed, o.output = output, o.report = report;
        o.arguments = arguments;
        return paraquad::mesh(region, o);
      },
      py::arg("region"), py::arg("method"), py::arg("k"), py::arg("size"), py::arg("size_min"),
      py::arg("size_max"), py::arg("threads"), py::arg("seed"), py::arg("output"),
      py::arg("report"), py::arg("arguments"), py::call_guard<py::gil_scoped_release>());
  m.def("read_mesh", &paraquad::read_mesh, py::arg("path"),
        py::call_guard<py::gil_scoped_release>());

  m.def(
      "partition",
      [](const paraquad::Region& region, const std::string& method, int k, double size, int threads,
         std::uint64_t seed, const std::string& output, const std::vector<std::string>& arguments) {
        paraquad::PartitionOptions o;
        o.method = method, o.k = k, o.size = size, o.threads = threads, o.seed = seed;
        o.output = output, o.arguments = arguments;
        paraquad::PartitionResult r;
        {
          py::gil_scoped_release release;
          r = paraquad::partition(region, o);
        }
        py::list polygons;
        for (const auto& p : r.polygons) {
          py::list rings;
          for (const auto& ring : p.rings) rings.append(array_of(ring));
          polygons.append(py::make_tuple(p.part, rings));
        }
        return py::make_tuple(polygons, r.report_json);
      },
      py::arg("region"), py::arg("method"), py::arg("k"), py::arg("size"), py::arg("threads"),
      py::arg("seed"), py::arg("output"), py::arg("arguments"));

  m.def(
      "quality",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
         const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& quads) {
        if (points.ndim() != 2 || points.shape(1) != 2)
          throw paraquad::InvalidInput("quality: points must be an N×2 array");
        if (quads.ndim() != 2 || quads.shape(1) != 4)
          throw paraquad::InvalidInput("quality: quads must be an M×4 array");
        py::gil_scoped_release release;
        return paraquad::quality(points.data(), points.shape(0), quads.data(), quads.shape(0)).json;
      },
      py::arg("points"), py::arg("quads"));
}
