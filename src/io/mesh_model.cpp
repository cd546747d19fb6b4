// paraquad — coastal model grids as sections (io/mesh_sections.hpp): SCHISM hgrid.gr3,
// ADCIRC fort.14 and SMS .2dm. Node ids are 1-based in all three; every boundary loop of
// the mesh is one land segment (no open boundary yet: every loop is mainland or island).
#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <unordered_map>

#include "core/error.hpp"
#include "io/mesh_sections_detail.hpp"

namespace paraquad {
namespace detail {

void boundary_loops(const QuadMesh& boundary, MeshOutline& o) {
  o.loops.clear();
  o.loop_island.clear();
  // Outgoing edges per vertex, in edge order: a pinch vertex (two loops through it) has two,
  // and the loop follows the one of its own ring first.
  std::unordered_map<std::int64_t, std::vector<std::size_t>> leaving;
  for (std::size_t e = 0; e < o.edges.size(); ++e) leaving[o.edges[e][0]].push_back(e);
  std::vector<std::uint8_t> used(o.edges.size(), 0);
  for (std::size_t start = 0; start < o.edges.size(); ++start) {
    if (used[start]) continue;
    std::vector<std::int64_t> loop;
    std::size_t e = start;
    double twice_area = 0.0;
    while (true) {
      used[e] = 1;
      loop.push_back(o.edges[e][0]);
      const Point a = boundary.coords[static_cast<std::size_t>(o.edges[e][0])];
      const Point b = boundary.coords[static_cast<std::size_t>(o.edges[e][1])];
      twice_area += cross(a, b);
      const auto& next = leaving[o.edges[e][1]];
      std::size_t pick = o.edges.size();
      for (const auto c : next)
        if (!used[c] && o.ring[c] == o.ring[e]) {
          pick = c;
          break;
        }
      if (pick == o.edges.size())
        for (const auto c : next)
          if (!used[c]) {
            pick = c;
            break;
          }
      if (pick == o.edges.size()) break;
      e = pick;
    }
    if (o.edges[e][1] != loop.front())
      throw InternalError(fmt::format(
          "mesh writer: the boundary edges from vertex {} do not close into a loop (it ends "
          "at vertex {})",
          loop.front(), o.edges[e][1]));
    // The domain is on the left of every boundary edge: the outer loop turns
    // counter-clockwise (positive area), an island's clockwise.
    o.loop_island.push_back(twice_area < 0 ? 1 : 0);
    o.loops.push_back(std::move(loop));
  }
}

namespace {

constexpr auto kNodeLine = FMT_COMPILE("{} {} {} {}\n");

/// Land segments in the order models want them: every exterior loop first, then islands
/// (ADCIRC lists all external boundaries before internal ones).
std::vector<std::size_t> land_order(const MeshOutline& o) {
  std::vector<std::size_t> order;
  for (const bool island : {false, true})
    for (std::size_t l = 0; l < o.loops.size(); ++l)
      if (static_cast<bool>(o.loop_island[l]) == island) order.push_back(l);
  return order;
}

/// SCHISM and ADCIRC share the boundary blocks; ADCIRC closes every loop by repeating its
/// first node at its end ("all no normal flow internal boundaries ... closed by repeating
/// the first node as the last node", as an exterior boundary that surrounds the domain),
/// SCHISM closes island loops itself and lists each node once.
void land_blocks(const MeshOutline& o, bool repeat_first, ChunkedOut& out) {
  out.text("0 = Number of open boundaries\n");
  out.text("0 = Total number of open boundary nodes\n");
  std::size_t total = 0;
  for (const auto& loop : o.loops) total += loop.size() + (repeat_first ? 1 : 0);
  out.text("{} = Number of land boundaries\n", o.loops.size());
  out.text("{} = Total number of land boundary nodes\n", total);
  std::size_t k = 0;
  for (const auto l : land_order(o)) {
    const auto& loop = o.loops[l];
    const int flag = o.loop_island[l] ? 1 : 0;
    out.text("{} {} = Number of nodes for land boundary {} ({})\n",
             loop.size() + (repeat_first ? 1 : 0), flag, ++k, flag ? "island" : "mainland");
    for (const auto v : loop) out.line(FMT_COMPILE("{}\n"), v + 1);
    if (repeat_first) out.line(FMT_COMPILE("{}\n"), loop.front() + 1);
  }
}

}  // namespace

void model_header_section(MeshFileFormat format, int id, const MeshOutline& o, ChunkedOut& out) {
  switch (format) {
    case MeshFileFormat::sms2dm:
      if (id == 0) {
        out.text("MESH2D\n");
        out.text("MESHNAME \"paraquad\"\n");
      } else {
        // Node strings: each loop closed (its first node again), ten ids a line, the
        // string's last id negative.
        for (const auto l : land_order(o)) {
          std::vector<std::int64_t> ids(o.loops[l].begin(), o.loops[l].end());
          ids.push_back(o.loops[l].front());
          for (std::size_t i = 0; i < ids.size(); i += 10) {
            out.text("NS");
            for (std::size_t j = i; j < std::min(ids.size(), i + 10); ++j)
              out.line(FMT_COMPILE(" {}"), j + 1 == ids.size() ? -(ids[j] + 1) : ids[j] + 1);
            out.text("\n");
          }
        }
      }
      break;
    case MeshFileFormat::gr3:
    case MeshFileFormat::adcirc14:
      if (id == 0) {
        out.text("paraquad mesh: {} {}, {} nodes{}\n",
                 format == MeshFileFormat::gr3 ? o.n_quads : 2 * o.n_quads,
                 format == MeshFileFormat::gr3 ? "quads" : "triangles", o.n_vertices,
                 o.crs.empty() ? std::string() : ", " + o.crs);
        out.text("{} {}\n", format == MeshFileFormat::gr3 ? o.n_quads : 2 * o.n_quads,
                 o.n_vertices);
      } else {
        land_blocks(o, format == MeshFileFormat::adcirc14, out);
      }
      break;
    default:
      throw InternalError("model_header_section: not a model grid format");
  }
}

void model_vertex_section(MeshFileFormat format, const MeshOutline& o, std::int64_t first,
                          std::span<const Point> coords, ChunkedOut& out) {
  // Depths from the outline's sampler (0 without one), in batches; coordinates in their
  // shortest round-trip form, which Fortran's list-directed reads take.
  constexpr std::size_t kBatch = 1 << 14;
  std::vector<double> depth;
  for (std::size_t i = 0; i < coords.size(); ++i) {
    if (i % kBatch == 0) {
      const auto n = std::min(kBatch, coords.size() - i);
      depth.assign(n, 0.0);
      if (o.depth) (void)o.depth(coords.subspan(i, n), depth);
    }
    const Point p = coords[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InternalError(fmt::format("mesh writer: vertex {} has a non-finite coordinate",
                                      first + static_cast<std::int64_t>(i)));
    const auto id = first + static_cast<std::int64_t>(i) + 1;
    if (format == MeshFileFormat::sms2dm)
      out.line(FMT_COMPILE("ND {} {} {} {}\n"), id, p.x, p.y, depth[i % kBatch]);
    else
      out.line(kNodeLine, id, p.x, p.y, depth[i % kBatch]);
  }
}

void model_quad_section(MeshFileFormat format, const MeshOutline& o, std::int64_t first,
                        std::span<const std::array<std::int64_t, 4>> quads,
                        std::span<const std::uint8_t> split_13, ChunkedOut& out) {
  for (std::size_t i = 0; i < quads.size(); ++i) {
    const auto& q = quads[i];
    for (const auto v : q)
      if (v < 0 || v >= o.n_vertices)
        throw InternalError(
            fmt::format("mesh writer: quad {} references vertex {}, but the mesh has {} vertices",
                        first + static_cast<std::int64_t>(i), v, o.n_vertices));
    const auto id = first + static_cast<std::int64_t>(i) + 1;
    if (format == MeshFileFormat::gr3) {
      out.line(FMT_COMPILE("{} 4 {} {} {} {}\n"), id, q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
    } else if (format == MeshFileFormat::sms2dm) {
      out.line(FMT_COMPILE("E4Q {} {} {} {} {} 1\n"), id, q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
    } else {
      // Two counter-clockwise triangles, 2i+1 and 2i+2, split along the shorter diagonal.
      const bool d13 = !split_13.empty() && split_13[i];
      const std::array<std::int64_t, 6> t =
          d13 ? std::array<std::int64_t, 6>{q[0], q[1], q[3], q[1], q[2], q[3]}
              : std::array<std::int64_t, 6>{q[0], q[1], q[2], q[0], q[2], q[3]};
      out.line(FMT_COMPILE("{} 3 {} {} {}\n{} 3 {} {} {}\n"), 2 * id - 1, t[0] + 1, t[1] + 1,
               t[2] + 1, 2 * id, t[3] + 1, t[4] + 1, t[5] + 1);
    }
  }
}

}  // namespace detail

std::vector<std::uint8_t> shorter_diagonal_13(std::span<const std::array<std::int64_t, 4>> quads,
                                              const std::function<Point(std::int64_t)>& at) {
  std::vector<std::uint8_t> split(quads.size(), 0);
  for (std::size_t i = 0; i < quads.size(); ++i) {
    const auto& q = quads[i];
    const Point a = at(q[0]), b = at(q[1]), c = at(q[2]), d = at(q[3]);
    const Point u = c - a, w = d - b;
    // Ties go to 0–2, so that the choice is a function of the coordinates alone.
    split[i] = dot(w, w) < dot(u, u) ? 1 : 0;
  }
  return split;
}

}  // namespace paraquad
