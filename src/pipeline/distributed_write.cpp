// paraquad — writing a distributed mesh (write_mesh_distributed, distributed.hpp): the file
// as a list of segments (io/mesh_sections.hpp), each formatted by the process holding its
// vertices or quads, laid out by part id.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"
#include "io/output_crs.hpp"
#include "pipeline/distributed.hpp"

namespace paraquad {
namespace {

using Sink = std::function<void(const char*, std::size_t)>;

/// Every segment of the file, in file order; each process produces only its own.
/// Node depths of the model grids, by process: rank 0's nodes, and each own part's interior
/// vertices (empty: no depths).
struct Depths {
  std::vector<double> nodes;
  std::vector<std::vector<double>> part;
};

std::vector<FileSegment> file_segments(const PipelineResult& plan, const DistributedMesh& dm,
                                       MeshFileFormat format, const MeshOutline& outline,
                                       const Depths& depths) {
  const auto& sub = plan.subregions;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  std::vector<FileSegment> segments;
  const auto add = [&](int rank, auto fill) {
    segments.push_back({rank, [fill](const Sink& sink) {
                          ChunkedOut out(sink);
                          fill(out);
                          out.flush();
                        }});
  };
  for (const auto& section : mesh_file_sections(format, outline.node_depth)) {
    if (section.kind == SectionKind::header) {
      add(0, [&, format, id = section.id](ChunkedOut& o) {
        format_header_section(format, id, outline, o);
      });
    } else if (section.kind == SectionKind::vertices) {
      add(0, [&, format, id = section.id](ChunkedOut& o) {
        format_vertex_section(format, id, outline, 0, dm.node_coords, sub.node_tag, depths.nodes,
                              o);
      });
      for (std::int32_t p = 0; p < k; ++p)
        add(dm.part_rank[p], [&, format, p, id = section.id](ChunkedOut& o) {
          const auto& c = dm.meshes[p].coords;
          const auto nb = sub.part_node[p].size();
          const std::span<const Point> interior(c.data() + nb, c.size() - nb);
          const std::vector<std::int32_t> zeros(interior.size(), 0);
          format_vertex_section(format, id, outline, dm.vertex_offset[p], interior, zeros,
                                depths.part.empty() ? std::span<const double>() : depths.part[p],
                                o);
        });
    } else {
      for (std::int32_t p = 0; p < k; ++p)
        add(dm.part_rank[p], [&, format, p, id = section.id](ChunkedOut& o) {
          // The part's quads in global numbering; the .vtu's SJ on the coordinates themselves.
          const auto& m = dm.meshes[p];
          const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
          std::vector<std::array<std::int64_t, 4>> quads(m.quads.size());
          for (std::size_t j = 0; j < quads.size(); ++j)
            for (int c = 0; c < 4; ++c) {
              const auto v = m.quads[j][c];
              quads[j][c] = v < nb ? sub.part_node[p][v] : dm.vertex_offset[p] + (v - nb);
            }
          const std::vector<std::int32_t> part(quads.size(), p);
          const std::vector<double> sj =
              format == MeshFileFormat::vtu ? scaled_jacobians(m) : std::vector<double>();
          // fort.14's diagonals from the part's own coordinates (the same points).
          const std::vector<std::uint8_t> split_13 =
              format == MeshFileFormat::adcirc14
                  ? shorter_diagonal_13(m.quads, [&](std::int64_t v) { return m.coords[v]; })
                  : std::vector<std::uint8_t>();
          format_quad_section(format, id, outline, dm.quad_offset[p], quads, part, sj, split_13, o);
        });
    }
  }
  return segments;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// Writes `segments` into a temporary file beside `path` (rank 0's name), renamed onto
/// `path` once every process has written. Returns the bytes this process wrote.
std::int64_t write_atomically(Exchange& ex, const std::filesystem::path& path,
                              std::span<const FileSegment> segments) {
  auto tmp = path;
  tmp.replace_filename(
      fmt::format(".{}.{}.tmp{}", path.stem().string(), ::getpid(), path.extension().string()));
  std::string name = tmp.string();
  std::vector<char> bytes(name.begin(), name.end());
  ex.broadcast(bytes, 0);
  name.assign(bytes.begin(), bytes.end());
  std::int64_t mine = 0;
  std::string error;
  try {
    mine = ex.write_file(name, segments);
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::error_code ec;
  if (ex.rank() == 0) {
    if (error.empty()) {
      std::filesystem::rename(name, path, ec);
      if (ec) error = fmt::format("{}: cannot write the file: {}", path.string(), ec.message());
    }
    if (!error.empty()) std::filesystem::remove(name, ec);
  }
  ex.throw_if_any(error);
  return mine;
}

/// The input's fault found on some ranks (`input_error` non-empty there) thrown on every
/// rank as an InputError, with the message of the lowest such rank.
void throw_input_error_if_any(Exchange& ex, const std::string& input_error) {
  if (!ex.any(!input_error.empty())) return;
  const auto all = ex.allgather(std::vector<char>(input_error.begin(), input_error.end()));
  for (const auto& text : all)
    if (!text.empty()) throw InputError(std::string(text.begin(), text.end()));
}

/// Part `p` (one of this rank's) as write_mesh_parts writes it: in ids that keep the global
/// order (nodes by node id, the part's interior vertices after them), its region-boundary
/// edges kept.
QuadMesh split_part_mesh(const PipelineResult& plan, const DistributedMesh& dm, std::int32_t p) {
  const auto& sub = plan.subregions;
  const auto N = dm.n_nodes;
  const auto& m = dm.meshes[p];
  const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
  QuadMesh g;
  g.crs = plan.prepared.crs;
  g.coords.assign(N + (m.n_vertices() - nb), Point{0, 0});
  g.vertex_tag.assign(g.coords.size(), 0);
  const auto id = [&](std::int64_t i) { return i < nb ? sub.part_node[p][i] : N + (i - nb); };
  for (std::int64_t i = 0; i < m.n_vertices(); ++i) {
    g.coords[id(i)] = m.coords[i];
    if (i < nb) g.vertex_tag[id(i)] = sub.node_tag[id(i)];
  }
  for (const auto& q : m.quads) g.quads.push_back({id(q[0]), id(q[1]), id(q[2]), id(q[3])});
  g.quad_part.assign(g.quads.size(), p);
  g.boundary_edges = dm.boundary.boundary_edges;
  g.boundary_edge_tag = dm.boundary.boundary_edge_tag;
  g.boundary_edge_ring = dm.boundary.boundary_edge_ring;
  return extract_part(g, p);
}

/// The figures of a summary (every field but the format), to send from rank 0.
std::vector<char> summary_bytes(const MeshFileSummary& s) {
  const std::int64_t i[] = {
      s.nodes,           s.elements,      s.edges,          s.quads_split,  s.mainland_segments,
      s.island_segments, s.open_segments, s.mainland_edges, s.island_edges, s.open_edges,
      s.depth,           s.depth_searched};
  const double d[] = {s.depth_min, s.depth_max};
  std::vector<char> bytes(sizeof i + sizeof d);
  std::memcpy(bytes.data(), i, sizeof i);
  std::memcpy(bytes.data() + sizeof i, d, sizeof d);
  return bytes;
}

MeshFileSummary summary_from_bytes(const std::vector<char>& bytes, std::string format) {
  std::int64_t i[12];
  double d[2];
  std::memcpy(i, bytes.data(), sizeof i);
  std::memcpy(d, bytes.data() + sizeof i, sizeof d);
  MeshFileSummary s;
  s.format = std::move(format);
  s.nodes = i[0], s.elements = i[1], s.edges = i[2], s.quads_split = i[3];
  s.mainland_segments = i[4], s.island_segments = i[5], s.open_segments = i[6];
  s.mainland_edges = i[7], s.island_edges = i[8], s.open_edges = i[9];
  s.depth = i[10] != 0, s.depth_searched = i[11];
  s.depth_min = d[0], s.depth_max = d[1];
  return s;
}

/// UGRID netCDF goes through libnetcdf, not byte segments: the whole mesh is gathered on
/// rank 0 (the numbering of the other formats' files) and written there by write_ugrid;
/// --split files by the ranks of their parts.
MeshFileSummary write_ugrid_distributed(Exchange& ex, const PipelineResult& plan,
                                        DistributedMesh& dm, const std::filesystem::path& path,
                                        bool split, const ModelGridOptions& model) {
  QuadMesh whole = gather_mesh(ex, plan, dm);
  std::string error, input_error;
  std::vector<char> bytes;
  if (ex.rank() == 0) {
    whole.boundary_edges = dm.boundary.boundary_edges;
    whole.boundary_edge_tag = dm.boundary.boundary_edge_tag;
    whole.boundary_edge_ring = dm.boundary.boundary_edge_ring;
    try {
      bytes = summary_bytes(write_ugrid(whole, path, model));
    } catch (const InputError& e) {
      input_error = e.what();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  whole = QuadMesh();
  throw_input_error_if_any(ex, input_error);
  ex.throw_if_any(error);
  ex.broadcast(bytes, 0);
  MeshFileSummary summary = summary_from_bytes(bytes, "ugrid-netcdf");
  if (!split) return summary;
  try {
    for (const auto p : dm.assignment[ex.rank()]) {
      write_ugrid(split_part_mesh(plan, dm, p), part_file_name(path, p), model);
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  ex.throw_if_any(error);
  return summary;
}

}  // namespace

double transform_distributed_for_output(Exchange& ex, DistributedMesh& dm, const std::string& from,
                                        const std::string& to) {
  double worst = 0.0;
  std::string input_error;
  try {
    worst = transform_for_output(from, to, dm.node_coords);
    for (const auto p : dm.assignment[ex.rank()])
      worst = std::max(worst, transform_for_output(from, to, dm.meshes[p].coords));
  } catch (const InputError& e) {
    input_error = e.what();
  }
  throw_input_error_if_any(ex, input_error);
  std::vector<double> w{worst};
  ex.max(w);
  return w[0];
}

MeshFileSummary write_mesh_distributed(Exchange& ex, const PipelineResult& plan,
                                       DistributedMesh& dm, const std::filesystem::path& path,
                                       MshFormat msh, bool split, const ModelGridOptions& model) {
  const auto ext = lower_extension(path);
  const MeshFileFormat format =
      mesh_file_format(path, msh == MshFormat::v41_binary  ? MeshFileFormat::msh41_binary
                             : msh == MshFormat::v22_ascii ? MeshFileFormat::msh22_ascii
                                                           : MeshFileFormat::msh41_ascii);
  if (format == MeshFileFormat::ugrid)
    return write_ugrid_distributed(ex, plan, dm, path, split, model);
  std::string error;
  std::vector<FileSegment> segments;
  MeshOutline outline;
  try {
    // The bounding box of every vertex: the minimum and maximum are exact reductions.
    Box box;
    for (const auto p : dm.assignment[ex.rank()])
      for (const auto& c : dm.meshes[p].coords) box.add(c);
    for (const auto& c : dm.node_coords) box.add(c);
    std::vector<double> lo{box.xmin, box.ymin}, hi{box.xmax, box.ymax};
    ex.min(lo);
    ex.max(hi);
    box = Box{lo[0], lo[1], hi[0], hi[1]};
    QuadMesh boundary = dm.boundary;
    boundary.coords = dm.node_coords;
    boundary.crs = model.crs.empty() ? plan.prepared.crs : model.crs;
    outline = mesh_outline(boundary, dm.n_vertices, dm.n_quads, box);
    if (is_model_grid(format)) add_model_grid_boundary(boundary, model.open_tag, outline);
    outline.node_depth = !is_model_grid(format) && model.depth;
  } catch (const std::exception& e) {
    error = e.what();
  }
  ex.throw_if_any(error);
  MeshFileSummary summary = mesh_file_summary(format, outline);
  Depths depths;
  if (model.depth) {
    // Every vertex's depth before any byte is written: rank 0 the nodes, each rank its
    // parts' interior vertices. A node without one is the input's fault, on every rank.
    DepthFigures figures;
    std::string input_error;
    try {
      if (ex.rank() == 0) depths.nodes = node_depths(model.depth, dm.node_coords, figures);
      depths.part.resize(dm.meshes.size());
      for (const auto p : dm.assignment[ex.rank()]) {
        const auto& c = dm.meshes[p].coords;
        const auto nb = plan.subregions.part_node[p].size();
        depths.part[p] =
            node_depths(model.depth, std::span<const Point>(c.data() + nb, c.size() - nb), figures);
      }
    } catch (const InputError& e) {
      input_error = e.what();
    }
    throw_input_error_if_any(ex, input_error);
    std::vector<double> range{figures.min, -figures.max};
    ex.min(range);
    summary.depth = true;
    summary.depth_min = range[0];
    summary.depth_max = -range[1];
    summary.depth_searched = ex.sum(figures.searched);
  }
  try {
    segments = file_segments(plan, dm, format, outline, depths);
  } catch (const std::exception& e) {
    error = e.what();
  }
  ex.throw_if_any(error);
  dm.own.bytes_written = write_atomically(ex, path, segments);
  if (!split) return summary;

  // --split: each part's file by its process, as write_mesh_parts writes it.
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  try {
    for (const auto p : dm.assignment[ex.rank()]) {
      write_mesh(split_part_mesh(plan, dm, p), part_file_name(path, p), msh, model);
    }
    if (ex.rank() == 0 && ext == ".vtu") write_pvtu_index(path, k, bool(model.depth));
  } catch (const std::exception& e) {
    error = e.what();
  }
  ex.throw_if_any(error);
  return summary;
}

}  // namespace paraquad
