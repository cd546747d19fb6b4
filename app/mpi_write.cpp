// paraquad CLI — collective output of a distributed mesh with MPI-IO (see mpi_driver.hpp).
#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <system_error>

#include "io/mesh_io.hpp"
#include "mpi_driver.hpp"
#include "mpi_util.hpp"

namespace paraquad::cli {
namespace {

/// One piece of the file: formatted by `rank`; bytes only there.
struct Segment {
  int rank = 0;
  std::string bytes;
};

/// Formats every segment of the file; each rank fills only its own.
std::vector<Segment> format_segments(const MpiWorld& world, const PipelineResult& plan,
                                     const DistributedMesh& dm, MeshFileFormat format,
                                     const MeshOutline& outline) {
  const auto& sub = plan.subregions;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  const int me = world.rank;
  // Per part of this rank: its interior vertices and its quads in global numbering.
  std::vector<std::vector<std::array<std::int64_t, 4>>> quads(k);
  std::vector<std::vector<std::int32_t>> part_ids(k);
  for (const auto p : dm.assignment[me]) {
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    for (const auto& q : dm.meshes[p].quads) {
      std::array<std::int64_t, 4> g;
      for (int c = 0; c < 4; ++c)
        g[c] = q[c] < nb ? sub.part_node[p][q[c]] : dm.vertex_offset[p] + (q[c] - nb);
      quads[p].push_back(g);
    }
    part_ids[p].assign(quads[p].size(), p);
  }
  std::vector<Segment> segments;
  const auto add = [&](int rank, const auto& fill) {
    segments.push_back({rank, {}});
    if (rank != me) return;
    std::string& s = segments.back().bytes;
    ChunkedOut out([&](const char* b, std::size_t n) { s.append(b, n); });
    fill(out);
    out.flush();
  };
  for (const auto& section : mesh_file_sections(format)) {
    if (section.kind == SectionKind::header) {
      add(0, [&](ChunkedOut& o) { format_header_section(format, section.id, outline, o); });
    } else if (section.kind == SectionKind::vertices) {
      add(0, [&](ChunkedOut& o) {
        format_vertex_section(format, section.id, outline, 0, dm.node_coords, sub.node_tag, o);
      });
      for (std::int32_t p = 0; p < k; ++p)
        add(dm.part_rank[p], [&](ChunkedOut& o) {
          const auto& c = dm.meshes[p].coords;
          const auto nb = sub.part_node[p].size();
          const std::span<const Point> interior(c.data() + nb, c.size() - nb);
          const std::vector<std::int32_t> zeros(interior.size(), 0);
          format_vertex_section(format, section.id, outline, dm.vertex_offset[p], interior, zeros,
                                o);
        });
    } else {
      for (std::int32_t p = 0; p < k; ++p)
        add(dm.part_rank[p], [&](ChunkedOut& o) {
          format_quad_section(format, section.id, outline, dm.quad_offset[p], quads[p], part_ids[p],
                              dm.sj[p], o);
        });
    }
  }
  return segments;
}

/// The temporary name beside `path` (rank 0's pid: one name for all ranks).
std::filesystem::path temporary_name(const std::filesystem::path& path) {
  auto tmp = path;
  tmp.replace_filename(
      fmt::format(".{}.{}.tmp{}", path.stem().string(), ::getpid(), path.extension().string()));
  return tmp;
}

/// Writes the segments at their offsets into a temporary file, then renames it onto
/// `path` (rank 0). Returns the bytes this rank wrote.
std::int64_t write_segments(const MpiWorld& world, const std::vector<Segment>& segments,
                            const std::filesystem::path& path) {
  std::vector<std::uint64_t> length(segments.size(), 0);
  for (std::size_t s = 0; s < segments.size(); ++s)
    if (segments[s].rank == world.rank) length[s] = segments[s].bytes.size();
  mpi::allreduce(length, MPI_UINT64_T, MPI_SUM);
  std::vector<std::uint64_t> offset(segments.size(), 0);
  std::uint64_t total = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) offset[s] = total, total += length[s];
  // This rank's pieces (at most 1 GB each: MPI counts are int).
  struct Piece {
    std::uint64_t at;
    const char* data;
    int n;
  };
  std::vector<Piece> pieces;
  std::int64_t mine = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (segments[s].rank != world.rank) continue;
    const auto& b = segments[s].bytes;
    for (std::size_t off = 0; off < b.size(); off += mpi::kChunk)
      pieces.push_back({offset[s] + off, b.data() + off,
                        static_cast<int>(std::min(mpi::kChunk, b.size() - off))});
    mine += static_cast<std::int64_t>(b.size());
  }
  std::int64_t calls = static_cast<std::int64_t>(pieces.size());
  MPI_Allreduce(MPI_IN_PLACE, &calls, 1, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);

  std::string tmp = world.rank == 0 ? temporary_name(path).string() : std::string();
  {
    int n = static_cast<int>(tmp.size());
    MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
    tmp.resize(n);
    MPI_Bcast(tmp.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  }
  MPI_File fh;
  int rc = MPI_File_open(MPI_COMM_WORLD, tmp.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY,
                         MPI_INFO_NULL, &fh);
  if (mpi::any(rc != MPI_SUCCESS)) {
    if (rc == MPI_SUCCESS) MPI_File_close(&fh);
    if (world.rank == 0) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
    }
    throw InternalError(fmt::format("{}: cannot create the file", path.string()));
  }
  bool ok = MPI_File_set_size(fh, static_cast<MPI_Offset>(total)) == MPI_SUCCESS;
  for (std::int64_t c = 0; c < calls; ++c) {
    MPI_Status status;
    const bool have = c < static_cast<std::int64_t>(pieces.size());
    const Piece p = have ? pieces[c] : Piece{0, nullptr, 0};
    int count = 0;
    const int r =
        MPI_File_write_at_all(fh, static_cast<MPI_Offset>(p.at), p.data, p.n, MPI_BYTE, &status);
    if (r == MPI_SUCCESS) MPI_Get_count(&status, MPI_BYTE, &count);
    ok = ok && r == MPI_SUCCESS && count == p.n;
  }
  ok = MPI_File_close(&fh) == MPI_SUCCESS && ok;
  const bool failed = mpi::any(!ok);
  std::string error;
  if (world.rank == 0) {
    std::error_code ec;
    if (failed) {
      std::filesystem::remove(tmp, ec);
      error = fmt::format("{}: write failed (disk full?)", path.string());
    } else {
      std::filesystem::rename(tmp, path, ec);
      if (ec) {
        std::filesystem::remove(tmp, ec);
        error = fmt::format("{}: cannot write the file: {}", path.string(), ec.message());
      }
    }
  }
  mpi::throw_if_any(error);
  return mine;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

void write_mesh_distributed(const MpiWorld& world, const PipelineResult& plan, DistributedMesh& dm,
                            const std::filesystem::path& path, MshFormat msh, bool split) {
  const auto ext = lower_extension(path);
  if (ext != ".msh" && ext != ".vtu")
    throw InputError(fmt::format("{}: unsupported mesh file extension '{}' (use .msh or .vtu)",
                                 path.string(), ext));
  const MeshFileFormat format = ext == ".vtu"                  ? MeshFileFormat::vtu
                                : msh == MshFormat::v41_binary ? MeshFileFormat::msh41_binary
                                : msh == MshFormat::v22_ascii  ? MeshFileFormat::msh22_ascii
                                                               : MeshFileFormat::msh41_ascii;
  const auto& sub = plan.subregions;
  const auto N = dm.n_nodes;
  std::string error;
  std::vector<Segment> segments;
  try {
    // The bounding box of every vertex: the minimum and maximum are exact reductions.
    Box box;
    for (const auto p : dm.assignment[world.rank])
      for (const auto& c : dm.meshes[p].coords) box.add(c);
    for (const auto& c : dm.node_coords) box.add(c);
    std::vector<double> lo{box.xmin, box.ymin}, hi{box.xmax, box.ymax};
    mpi::allreduce(lo, MPI_DOUBLE, MPI_MIN);
    mpi::allreduce(hi, MPI_DOUBLE, MPI_MAX);
    box = Box{lo[0], lo[1], hi[0], hi[1]};
    QuadMesh boundary = dm.boundary;
    if (world.rank == 0) boundary.coords = dm.node_coords;
    const MeshOutline outline = mesh_outline(boundary, dm.n_vertices, dm.n_quads, box);
    segments = format_segments(world, plan, dm, format, outline);
  } catch (const std::exception& e) {
    error = e.what();
  }
  mpi::throw_if_any(error);
  dm.own.bytes_written = write_segments(world, segments, path);
  if (!split) return;

  // --split: each part's file by its rank, as write_mesh_parts writes it.
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  try {
    for (const auto p : dm.assignment[world.rank]) {
      const auto& m = dm.meshes[p];
      const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
      // The part in ids that keep the global order: nodes by node id, interior after them.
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
      write_mesh(extract_part(g, p), part_file_name(path, p), msh);
    }
    if (world.rank == 0 && ext == ".vtu") write_pvtu_index(path, k);
  } catch (const std::exception& e) {
    error = e.what();
  }
  mpi::throw_if_any(error);
}

}  // namespace paraquad::cli
