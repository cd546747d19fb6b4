// Tests of the pipeline (pipeline/mesh_partitioned.hpp): every mesh valid (SPEC §2) for
// several methods and k, on a region with holes, islands and parts touching the boundary
// several times; separators shared bitwise; the same bytes for any thread count; a failing
// subregion reported by its id; the file writers' sections, cut into blocks anywhere, give
// the whole file (what the MPI writer relies on).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

void add_rect(Region& r, Box b, bool hole, int per_side) {
  std::vector<Point> pts;
  const Point c[4] = {{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < per_side; ++k)
      pts.push_back(c[s] + (static_cast<double>(k) / per_side) * (c[(s + 1) % 4] - c[s]));
  if (hole) std::reverse(pts.begin(), pts.end());
  r.begin_ring(hole, RingSource{0, hole ? 0 : static_cast<std::int32_t>(r.n_rings() + 1), 0});
  for (const Point& p : pts) r.add_point(p);
  r.end_ring();
}

// A plate with two holes and a separate island (a second component).
Region plate() {
  Region r;
  r.source = "plate";
  add_rect(r, {0, 0, 60, 40}, false, 60);
  r.ring_source.back() = RingSource{0, 0, 0};
  add_rect(r, {10, 10, 22, 22}, true, 12);
  r.ring_source.back() = RingSource{0, 0, 1};
  add_rect(r, {35, 5, 38, 33}, true, 14);
  r.ring_source.back() = RingSource{0, 0, 2};
  add_rect(r, {64, 10, 72, 18}, false, 8);
  r.ring_source.back() = RingSource{0, 1, 0};
  validate_region(r, Context{});
  return r;
}

Region key_region() {
  Region r = make_builtin("builtin:key:1500");
  validate_region(r, Context{});
  return r;
}

PipelineResult run(const Region& region, const std::string& method, int k, int threads,
                   std::int64_t cells = 800) {
  PipelineOptions o;
  o.partition.method = method;
  o.partition.k = k;
  o.partition.cvt.cells = cells;
  o.partition.cvt.iterations = 40;
  Context ctx;
  ctx.threads = threads;
  return mesh_partitioned(region, o, ctx);
}

void expect_valid(const PipelineResult& r, const std::string& what) {
  const MeshQuality q = assess_quality(r.mesh, &r.prepared);
  EXPECT_TRUE(q.valid) << what << ": " << (q.problems.empty() ? "" : q.problems.front());
  EXPECT_EQ(q.inverted, 0) << what;
  EXPECT_GT(q.sj_min, 0.0) << what;
  EXPECT_EQ(q.n_non_quads, 0) << what;
  // Every part produced quads, and the parts' quads add up.
  std::int64_t quads = 0;
  for (const auto& p : r.per_part) {
    EXPECT_TRUE(p.error.empty()) << what << " part " << p.part << ": " << p.error;
    EXPECT_GT(p.n_quads, 0) << what << " part " << p.part;
    quads += p.n_quads;
  }
  EXPECT_EQ(quads, r.mesh.n_quads()) << what;
}

TEST(Pipeline, KeyMeshesValidForCvtGpAndCvtAtSeveralK) {
  const Region key = key_region();
  for (const auto& [method, k] : {std::pair{"cvt-gp", 4}, std::pair{"cvt-gp", 16},
                                  std::pair{"cvt-gp", 37}, std::pair{"cvt", 12}}) {
    const auto r = run(key, method, k, 2);
    expect_valid(r, std::string(method) + " k=" + std::to_string(k));
    EXPECT_EQ(r.partition.partition.k >= k, true);
  }
}

TEST(Pipeline, PlateWithHolesAndAnIslandMeshesValid) {
  const Region region = plate();
  for (int k : {2, 5, 9, 24}) {
    const auto r = run(region, "cvt-gp", k, 2, 600);
    expect_valid(r, "plate k=" + std::to_string(k));
    // Two parts: one per component (plate, island), so no separator; more parts cut the
    // plate, and some part then touches the region boundary in several places.
    if (k > 2) {
      EXPECT_GT(r.subregions.n_curves, 0);
    }
  }
}

TEST(Pipeline, SeparatorVerticesAreSharedNotDuplicated) {
  const Region key = key_region();
  const auto r = run(key, "cvt-gp", 8, 1);
  // Conformity (every interior edge in two quads) is checked by validity; in addition no
  // two mesh vertices coincide, so nothing was joined by tolerance or left unjoined.
  std::vector<std::pair<double, double>> xy;
  for (const Point& p : r.mesh.coords) xy.emplace_back(p.x, p.y);
  std::sort(xy.begin(), xy.end());
  EXPECT_EQ(std::adjacent_find(xy.begin(), xy.end()), xy.end());
  // Every separator curve has an even number of segments: the subregions are even.
  for (const Region& sub : r.subregions.part_region) EXPECT_EQ(sub.n_points() % 2, 0) << sub.source;
  EXPECT_GT(r.relaxed_vertices, 0);
}

std::string msh_bytes(const QuadMesh& mesh) {
  const auto path =
      std::filesystem::temp_directory_path() / ("pq-det-" + std::to_string(::getpid()) + ".msh");
  write_mesh(mesh, path, MshFormat::v41_binary);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove(path);
  return ss.str();
}

TEST(Pipeline, SameBytesForOneTwoAndThreeThreads) {
  const Region key = key_region();
  const std::string one = msh_bytes(run(key, "cvt-gp", 12, 1).mesh);
  EXPECT_EQ(msh_bytes(run(key, "cvt-gp", 12, 2).mesh), one);
  EXPECT_EQ(msh_bytes(run(key, "cvt-gp", 12, 3).mesh), one);
}

TEST(Pipeline, RelaxationNeverDropsAQuadBelowItsBound) {
  const Region key = key_region();
  PipelineOptions o;
  o.partition.k = 8;
  o.partition.cvt.cells = 800;
  o.partition.cvt.iterations = 30;
  o.relax_iterations = 0;
  const auto unrelaxed = mesh_partitioned(key, o, Context{});
  o.relax_iterations = 50;
  const auto relaxed = mesh_partitioned(key, o, Context{});
  const MeshQuality a = assess_quality(unrelaxed.mesh, &unrelaxed.prepared);
  const MeshQuality b = assess_quality(relaxed.mesh, &relaxed.prepared);
  ASSERT_EQ(a.quad_sj.size(), b.quad_sj.size());
  for (std::size_t q = 0; q < a.quad_sj.size(); ++q)
    EXPECT_GE(b.quad_sj[q], std::min(0.2, a.quad_sj[q]) - 1e-12) << "quad " << q;
  EXPECT_GE(b.sj_mean, a.sj_mean - 1e-3);
  // Region boundary vertices did not move.
  for (std::int64_t v = 0; v < relaxed.mesh.n_vertices(); ++v)
    if (relaxed.mesh.vertex_tag[v] > 0) {
      EXPECT_EQ(relaxed.mesh.coords[v], unrelaxed.mesh.coords[v]);
    }
}

// The pieces the collective writer puts together: every section, with the vertex and quad
// sections cut into uneven blocks, end to end, are the bytes write_msh / write_vtu write.
TEST(Pipeline, FileSectionsCutIntoBlocksGiveTheWholeFile) {
  const Region key = key_region();
  const QuadMesh mesh = run(key, "cvt-gp", 6, 2).mesh;
  const auto dir = std::filesystem::temp_directory_path();
  const auto sj = scaled_jacobians(mesh);
  const auto tags = vtu_vertex_tags(mesh);
  Box box;
  for (const auto& p : mesh.coords) box.add(p);
  const MeshOutline outline = mesh_outline(mesh, mesh.n_vertices(), mesh.n_quads(), box);
  const auto cuts = [](std::int64_t n) {
    return std::vector<std::int64_t>{0, 1, n / 3, n / 3, n / 2 + 7, n - 1, n};
  };
  const std::pair<MeshFileFormat, MshFormat> formats[] = {
      {MeshFileFormat::msh41_ascii, MshFormat::v41_ascii},
      {MeshFileFormat::msh41_binary, MshFormat::v41_binary},
      {MeshFileFormat::msh22_ascii, MshFormat::v22_ascii},
      {MeshFileFormat::vtu, MshFormat::v41_ascii}};
  for (const auto& [format, msh] : formats) {
    std::string pieces;
    ChunkedOut out([&](const char* b, std::size_t n) { pieces.append(b, n); });
    int blocks = 0;
    for (const auto& s : mesh_file_sections(format)) {
      if (s.kind == SectionKind::header) {
        format_header_section(format, s.id, outline, out);
        continue;
      }
      const bool vertices = s.kind == SectionKind::vertices;
      const auto c = cuts(vertices ? mesh.n_vertices() : mesh.n_quads());
      for (std::size_t i = 0; i + 1 < c.size(); ++i) {
        const auto a = static_cast<std::size_t>(c[i]), n = static_cast<std::size_t>(c[i + 1]) - a;
        if (vertices)
          format_vertex_section(format, s.id, outline, c[i], std::span(mesh.coords).subspan(a, n),
                                std::span(tags).subspan(a, n), out);
        else
          format_quad_section(format, s.id, outline, c[i], std::span(mesh.quads).subspan(a, n),
                              std::span(mesh.quad_part).subspan(a, n), std::span(sj).subspan(a, n),
                              out);
        out.flush();
        ++blocks;
      }
    }
    out.flush();
    const auto path = dir / ("pq-sections-" + std::to_string(::getpid()) +
                             (format == MeshFileFormat::vtu ? ".vtu" : ".msh"));
    write_mesh(mesh, path, msh);
    std::ifstream in(path, std::ios::binary);
    std::stringstream whole;
    whole << in.rdbuf();
    std::filesystem::remove(path);
    EXPECT_GT(blocks, 6);
    EXPECT_GT(whole.str().size(), 1000u);
    EXPECT_TRUE(pieces == whole.str()) << "format " << static_cast<int>(format);
  }
}

}  // namespace
}  // namespace paraquad
