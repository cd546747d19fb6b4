// paraquad — coastal model grids as sections (io/mesh_sections.hpp): SCHISM hgrid.gr3,
// ADCIRC fort.14 and SMS .2dm. Node ids are 1-based in all three; the boundary loops are
// cut into open segments (the edges tagged outline.open_tag) and land segments (mainland on
// an outer loop, island on a hole's).
#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "io/mesh_sections_detail.hpp"

namespace paraquad {
namespace detail {

void boundary_loops(const QuadMesh& boundary, MeshOutline& o) {
  o.loops.clear();
  o.loop_island.clear();
  o.loop_tag.clear();
  // Outgoing edges per vertex, in edge order: a pinch vertex (two loops through it) has two,
  // and the loop follows the one of its own ring first.
  std::unordered_map<std::int64_t, std::vector<std::size_t>> leaving;
  for (std::size_t e = 0; e < o.edges.size(); ++e) leaving[o.edges[e][0]].push_back(e);
  std::vector<std::uint8_t> used(o.edges.size(), 0);
  for (std::size_t start = 0; start < o.edges.size(); ++start) {
    if (used[start]) continue;
    std::vector<std::int64_t> loop;
    std::vector<std::int32_t> tags;
    std::size_t e = start;
    double twice_area = 0.0;
    while (true) {
      used[e] = 1;
      loop.push_back(o.edges[e][0]);
      tags.push_back(o.tag[e]);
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
    o.loop_tag.push_back(std::move(tags));
  }
}

std::vector<ModelSegment> model_segments(const MeshOutline& o) {
  std::vector<ModelSegment> open, mainland, island;
  for (std::size_t l = 0; l < o.loops.size(); ++l) {
    const auto& loop = o.loops[l];
    const auto& tags = o.loop_tag[l];
    const std::size_t n = loop.size();
    const int flag = o.loop_island[l] ? 1 : 0;
    const auto is_open = [&](std::size_t i) { return o.open_tag > 0 && tags[i % n] == o.open_tag; };
    std::size_t n_open = 0;
    for (std::size_t i = 0; i < n; ++i) n_open += is_open(i);
    if (n_open == 0 || n_open == n) {
      (n_open ? open : flag ? island : mainland).push_back({n_open > 0, flag, true, loop});
      continue;
    }
    // Runs of open and land edges, from the first edge that starts an open run; a run of
    // edges i .. j-1 holds nodes i .. j (its neighbours share its end nodes).
    std::size_t i0 = 0;
    while (!(is_open(i0) && !is_open(i0 + n - 1))) ++i0;
    for (std::size_t i = i0; i < i0 + n;) {
      std::size_t j = i;
      while (j < i0 + n && is_open(j) == is_open(i)) ++j;
      ModelSegment s{is_open(i), flag, false, {}};
      for (std::size_t k = i; k <= j; ++k) s.nodes.push_back(loop[k % n]);
      (s.open ? open : flag ? island : mainland).push_back(std::move(s));
      i = j;
    }
  }
  std::vector<ModelSegment> all = std::move(open);
  all.insert(all.end(), mainland.begin(), mainland.end());
  all.insert(all.end(), island.begin(), island.end());
  return all;
}

namespace {

constexpr auto kNodeLine = FMT_COMPILE("{} {} {} {}\n");

/// SCHISM and ADCIRC share the boundary blocks (model_segments: open segments, then
/// mainland, then islands); ADCIRC closes every whole loop by repeating its first node at
/// its end ("all no normal flow internal boundaries ... closed by repeating the first node
/// as the last node", as an exterior boundary that surrounds the domain), SCHISM closes
/// island loops itself and lists each node once. Open segments are ADCIRC's IBTYPEE 0
/// (elevation specified).
void boundary_blocks(const MeshOutline& o, bool repeat_first, ChunkedOut& out) {
  const auto segments = model_segments(o);
  const auto size = [&](const ModelSegment& s) {
    return s.nodes.size() + (repeat_first && s.closed ? 1 : 0);
  };
  for (const bool open : {true, false}) {
    std::size_t count = 0, total = 0;
    for (const auto& s : segments)
      if (s.open == open) ++count, total += size(s);
    out.text("{} = Number of {} boundaries\n", count, open ? "open" : "land");
    out.text("{} = Total number of {} boundary nodes\n", total, open ? "open" : "land");
    std::size_t k = 0;
    for (const auto& s : segments) {
      if (s.open != open) continue;
      if (open)
        out.text("{}{} = Number of nodes for open boundary {}\n", size(s), repeat_first ? " 0" : "",
                 ++k);
      else
        out.text("{} {} = Number of nodes for land boundary {} ({})\n", size(s), s.flag, ++k,
                 s.flag ? "island" : "mainland");
      for (const auto v : s.nodes) out.line(FMT_COMPILE("{}\n"), v + 1);
      if (repeat_first && s.closed) out.line(FMT_COMPILE("{}\n"), s.nodes.front() + 1);
    }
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
        // Node strings, one per boundary segment (model_segments), a whole loop closed by
        // its first node again; ten ids a line, the string's last id negative.
        for (const auto& seg : model_segments(o)) {
          std::vector<std::int64_t> ids = seg.nodes;
          if (seg.closed) ids.push_back(seg.nodes.front());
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
        boundary_blocks(o, format == MeshFileFormat::adcirc14, out);
      }
      break;
    default:
      throw InternalError("model_header_section: not a model grid format");
  }
}

void model_vertex_section(MeshFileFormat format, std::int64_t first, std::span<const Point> coords,
                          std::span<const double> depth, ChunkedOut& out) {
  // Coordinates in their shortest round-trip form, which Fortran's list-directed reads take.
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const double d = depth.empty() ? 0.0 : depth[i];
    const Point p = coords[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InternalError(fmt::format("mesh writer: vertex {} has a non-finite coordinate",
                                      first + static_cast<std::int64_t>(i)));
    const auto id = first + static_cast<std::int64_t>(i) + 1;
    if (format == MeshFileFormat::sms2dm)
      out.line(FMT_COMPILE("ND {} {} {} {}\n"), id, p.x, p.y, d);
    else
      out.line(kNodeLine, id, p.x, p.y, d);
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
