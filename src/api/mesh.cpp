// The library's meshes: mesh(), read_mesh(), quality(), and the Mesh handle.

#include <fmt/format.h>

#include "api_detail.hpp"
#include "commands.hpp"
#include "io/mesh_io.hpp"
#include "quadmesh/quality.hpp"

// The public headers last (api_detail.hpp says why).
// clang-format off
#include "paraquad/mesh.hpp"
#include "paraquad/paraquad.hpp"
// clang-format on

namespace paraquad {
inline namespace api {

Mesh::Mesh(std::shared_ptr<detail::MeshData> data) : data_(std::move(data)) {}

std::int64_t Mesh::n_points() const { return data_->mesh.n_vertices(); }
std::int64_t Mesh::n_quads() const { return data_->mesh.n_quads(); }
// Point is two doubles, std::array<std::int64_t, 4> four integers: both without padding.
const double* Mesh::points() const { return &data_->mesh.coords.data()->x; }
const std::int64_t* Mesh::quads() const { return data_->mesh.quads.data()->data(); }
const std::int32_t* Mesh::part() const { return data_->mesh.quad_part.data(); }
const std::int32_t* Mesh::point_tag() const { return data_->mesh.vertex_tag.data(); }
const std::string& Mesh::report_json() const { return data_->report_json; }
const std::string& Mesh::crs() const { return data_->mesh.crs; }

void Mesh::write(const std::string& path) const {
  detail::translate_errors(false, [&] {
    check_mesh_path(path);
    ModelGridOptions model;
    model.open_tag = data_->open_tag;
    write_mesh(data_->mesh, path, MshFormat::v41_ascii, model);
  });
}

Mesh mesh(const Region& region, const MeshOptions& options) {
  std::vector<std::string> args = detail::common_arguments(
      options.method, options.k, options.size, options.threads, options.seed, options.output);
  if (options.size_min > 0)
    args.insert(args.end(), {"--size-min", detail::number_argument(options.size_min)});
  if (options.size_max > 0)
    args.insert(args.end(), {"--size-max", detail::number_argument(options.size_max)});
  if (!options.report.empty()) args.insert(args.end(), {"--report", options.report});
  args.insert(args.end(), options.arguments.begin(), options.arguments.end());
  detail::CommandResult r = detail::run_command("mesh", region.data().region, args);
  auto data = std::make_shared<detail::MeshData>();
  data->mesh = std::move(r.mesh);
  data->report_json = r.report.dump(2);
  data->open_tag = r.open_tag;
  return Mesh(std::move(data));
}

Mesh read_mesh(const std::string& path) {
  auto data = std::make_shared<detail::MeshData>();
  detail::translate_errors(false, [&] { data->mesh = read_msh(path); });
  if (data->mesh.quad_part.empty()) data->mesh.quad_part.assign(data->mesh.quads.size(), 0);
  if (data->mesh.vertex_tag.empty()) data->mesh.vertex_tag.assign(data->mesh.coords.size(), 0);
  return Mesh(std::move(data));
}

Quality quality(const double* points, std::int64_t n_points, const std::int64_t* quads,
                std::int64_t n_quads) {
  if (n_points < 0 || n_quads < 0) throw InvalidInput("quality: negative array size");
  QuadMesh mesh;
  mesh.coords.resize(static_cast<std::size_t>(n_points));
  for (std::int64_t i = 0; i < n_points; ++i) mesh.coords[i] = {points[2 * i], points[2 * i + 1]};
  mesh.quads.resize(static_cast<std::size_t>(n_quads));
  for (std::int64_t q = 0; q < n_quads; ++q)
    for (int c = 0; c < 4; ++c) {
      const std::int64_t v = quads[4 * q + c];
      if (v < 0 || v >= n_points)
        throw InvalidInput(
            fmt::format("quality: quad {} corner {}: vertex {} out of range "
                        "(0 .. {})",
                        q, c, v, n_points - 1));
      mesh.quads[q][c] = v;
    }
  Quality out;
  detail::translate_errors(false, [&] {
    const MeshQuality q = assess_quality(mesh, nullptr);
    out.n_points = q.n_vertices;
    out.n_quads = q.n_quads;
    out.valid = q.valid;
    out.problems = q.problems;
    out.inverted = q.inverted;
    out.sj_mean = q.sj_mean;
    out.sj_std = q.sj_std;
    out.sj_min = q.sj_min;
    out.singularities = q.singularities;
    out.singularities_boundary = q.singularities_boundary;
    out.json = cli::mesh_json(q).dump(2);
  });
  return out;
}

const char* version() { return PARAQUAD_VERSION; }

}  // namespace api
}  // namespace paraquad
