#include "quadmesh/quality.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <fmt/format.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <unordered_map>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"

namespace paraquad {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;
using KSegment = Kernel::Segment_2;
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

KPoint kp(Point p) { return {p.x, p.y}; }

/// One directed quad edge, keyed by its unordered vertex pair: 16 bytes (the direction in
/// the low bit of the second field), 4 per quad, the largest array of the check.
struct HalfEdge {
  std::int64_t lo, hi_forward;  ///< hi * 2 + (lo -> hi in the quad's orientation)
  HalfEdge(std::int64_t l, std::int64_t h, bool f) : lo(l), hi_forward(h * 2 + f) {}
  std::int64_t low() const { return lo; }
  std::int64_t hi() const { return hi_forward >> 1; }
  bool forward() const { return hi_forward & 1; }
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : hi_forward < o.hi_forward;
  }
};
/// The same in 8 bytes, for meshes of fewer than 2^31 vertices (the check's largest array:
/// four per quad, it was the peak of `paraquad mesh` once the triangulation shrank).
struct PackedHalfEdge {
  std::uint64_t key;  ///< lo << 32 | hi << 1 | forward
  PackedHalfEdge(std::int64_t l, std::int64_t h, bool f)
      : key(static_cast<std::uint64_t>(l) << 32 | static_cast<std::uint64_t>(h) << 1 | f) {}
  std::int64_t low() const { return static_cast<std::int64_t>(key >> 32); }
  std::int64_t hi() const { return static_cast<std::int64_t>((key & 0xffffffffu) >> 1); }
  bool forward() const { return key & 1; }
  bool operator<(const PackedHalfEdge& o) const { return key < o.key; }
};

/// The mesh's coordinates relative to `origin`, computed where they are read (the same
/// subtraction, so the same bits) instead of held in a copy of every vertex.
struct Shifted {
  const std::vector<Point>& coords;
  Point origin;
  Point operator[](std::int64_t v) const { return coords[v] - origin; }
  std::size_t size() const { return coords.size(); }
};

/// Boundary edges that cross, touch or overlap each other: what a T-junction, a crack or
/// overlapping quads leave behind. Two boundary edges may only share an endpoint.
std::int64_t count_boundary_conflicts(const Shifted& xy,
                                      const std::vector<std::array<std::int64_t, 2>>& edges) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t,
                                                        CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  boxes.reserve(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Point a = xy[edges[e][0]], b = xy[edges[e][1]];
    boxes.emplace_back(CGAL::Bbox_2(std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x),
                                    std::max(a.y, b.y)),
                       e);
  }
  std::int64_t conflicts = 0;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& ba, const Box& bb) {
    const auto& e = edges[ba.info()];
    const auto& f = edges[bb.info()];
    std::int64_t shared = -1, oe = -1, of = -1;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        if (e[i] == f[j]) shared = e[i], oe = e[1 - i], of = f[1 - j];
    if (shared >= 0) {
      if (oe == of) return;  // the same pair of vertices twice: counted as non-manifold
      // Sharing one end is fine unless the two edges overlap along a line.
      if (CGAL::orientation(kp(xy[shared]), kp(xy[oe]), kp(xy[of])) == CGAL::COLLINEAR &&
          CGAL::angle(kp(xy[oe]), kp(xy[shared]), kp(xy[of])) == CGAL::ACUTE)
        ++conflicts;
      return;
    }
    if (CGAL::do_intersect(KSegment(kp(xy[e[0]]), kp(xy[e[1]])),
                           KSegment(kp(xy[f[0]]), kp(xy[f[1]]))))
      ++conflicts;
  });
  return conflicts;
}

/// Distances from points to the region's boundary, through an R-tree of its segments.
class BoundaryDistance {
 public:
  explicit BoundaryDistance(const Region& region) : region_(region) {
    std::vector<Value> values;
    for (std::int64_t r = 0; r < region.n_rings(); ++r)
      for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
        const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
        values.emplace_back(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                                 BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
                            std::pair{i, region.next_in_ring(r, i)});
      }
    tree_ = Tree(values.begin(), values.end());
  }

  /// True when p is within tol of some boundary segment.
  bool within(Point p, double tol) const {
    hits_.clear();
    tree_.query(bgi::intersects(BBox(BPoint(p.x - tol, p.y - tol), BPoint(p.x + tol, p.y + tol))),
                std::back_inserter(hits_));
    for (const auto& [box, seg] : hits_) {
      const Point a = region_.points[seg.first], d = region_.points[seg.second] - a;
      const double l2 = dot(d, d);
      const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
      if (distance(p, a + t * d) <= tol) return true;
    }
    return false;
  }

 private:
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  using Value = std::pair<BBox, std::pair<std::int64_t, std::int64_t>>;
  using Tree = bgi::rtree<Value, bgi::rstar<16>>;
  const Region& region_;
  Tree tree_;
  mutable std::vector<Value> hits_;
};

}  // namespace

double scaled_jacobian(Point a, Point b, Point c, Point d) {
  // The corners' SJ from the four edges (each length computed once, no hypot: this is
  // the mesher's innermost loop).
  const Point e0 = b - a, e1 = c - b, e2 = d - c, e3 = a - d;
  const double l0 = dot(e0, e0), l1 = dot(e1, e1), l2 = dot(e2, e2), l3 = dot(e3, e3);
  auto corner = [](double x, double la, double lb) {
    const double l = la * lb;
    return l > 0 ? x / std::sqrt(l) : -1.0;
  };
  // The corners are never NaN (the readers and the region validation refuse non-finite
  // coordinates): a plain minimum, not std::fmin (a library call that keeps NaN semantics,
  // 1.5 % of the mesher).
  auto min = [](double p, double q) { return q < p ? q : p; };
  return min(min(corner(cross(e3, e0), l3, l0), corner(cross(e0, e1), l0, l1)),
             min(corner(cross(e1, e2), l1, l2), corner(cross(e2, e3), l2, l3)));
}

std::vector<double> scaled_jacobians(const QuadMesh& mesh) {
  std::vector<double> sj(mesh.quads.size());
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    const auto& v = mesh.quads[q];
    sj[q] =
        scaled_jacobian(mesh.coords[v[0]], mesh.coords[v[1]], mesh.coords[v[2]], mesh.coords[v[3]]);
  }
  return sj;
}

std::int64_t walk_boundary_loops(std::span<const std::array<std::int64_t, 2>> edges,
                                 std::int64_t n_vertices,
                                 const std::function<void(std::span<const std::int64_t>)>& visit) {
  std::unordered_map<std::int64_t, std::int64_t> succ;
  succ.reserve(edges.size() * 2);
  std::int64_t branching = 0;
  for (const auto& e : edges)
    if (!succ.emplace(e[0], e[1]).second) ++branching;
  std::vector<std::uint8_t> seen(n_vertices, 0);
  std::vector<std::int64_t> loop;
  for (const auto& e : edges) {
    if (seen[e[0]]) continue;
    loop.clear();
    for (auto x = e[0]; !seen[x];) {
      seen[x] = 1;
      loop.push_back(x);
      const auto it = succ.find(x);
      if (it == succ.end()) break;
      x = it->second;
    }
    visit(loop);
  }
  return branching;
}

int ideal_boundary_valence(Point p0, Point p1, Point p2) {
  const Point d1 = p0 - p1, d2 = p2 - p1;
  const double ang = std::atan2(cross(d1, d2), dot(d1, d2));
  const double alpha = 2 * std::numbers::pi - (ang > 0 ? ang : ang + 2 * std::numbers::pi);
  return std::max(1, static_cast<int>(std::lround(alpha / (std::numbers::pi / 2))));
}

MeshQuality assess_quality(const QuadMesh& mesh, const Region* region, double area_rtol) {
  MeshQuality out;
  out.n_vertices = mesh.n_vertices();
  out.n_quads = mesh.n_quads();
  out.n_non_quads = mesh.n_non_quad_elements;
  auto problem = [&](std::string s) { out.problems.push_back(std::move(s)); };
  if (out.n_non_quads) problem(fmt::format("{} elements are not quads", out.n_non_quads));
  if (mesh.quads.empty()) {
    problem("the mesh has no quads");
    return out;
  }
  for (const auto& q : mesh.quads)
    for (auto v : q)
      if (v < 0 || v >= out.n_vertices) {
        problem(fmt::format("a quad uses vertex {}, which does not exist", v));
        return out;
      }

  // Work relative to the centroid of the vertices: projected coordinates are ~10^6 m and
  // the shoelace sums would otherwise lose digits.
  Point origin{};
  for (const auto& p : mesh.coords) origin = origin + p;
  origin = (1.0 / static_cast<double>(std::max<std::int64_t>(1, out.n_vertices))) * origin;
  const Shifted xy{mesh.coords, origin};

  // Orientation: quads are taken counter-clockwise; a mesh that is clockwise throughout
  // (majority) is flipped for the figures, and the flip is reported. The flip is applied
  // where a quad is read (quad(q)), not to a copy of the quads.
  const auto n_quads = mesh.quads.size();
  auto twice_area = [&](const std::array<std::int64_t, 4>& v) {
    double twice = 0;
    for (int i = 0; i < 4; ++i) twice += cross(xy[v[i]], xy[v[(i + 1) % 4]]);
    return twice;
  };
  std::int64_t negative = 0;
  for (const auto& v : mesh.quads) negative += 0.5 * twice_area(v) < 0;
  out.clockwise = negative * 2 > out.n_quads;
  auto quad = [&](std::size_t q) {
    auto v = mesh.quads[q];
    if (out.clockwise) std::swap(v[1], v[3]);
    return v;
  };
  // Each area as the unflipped quad gives it, negated for a flipped mesh: the same values,
  // summed in the same order, as before.
  for (const auto& v : mesh.quads) {
    const double a = 0.5 * twice_area(v);
    out.mesh_area += out.clockwise ? -a : a;
  }

  out.quad_sj.resize(n_quads);
  double sum = 0, sum2 = 0;
  out.sj_min = INFINITY;
  for (std::size_t q = 0; q < n_quads; ++q) {
    const auto v = quad(q);
    const double sj = scaled_jacobian(xy[v[0]], xy[v[1]], xy[v[2]], xy[v[3]]);
    out.quad_sj[q] = sj;
    sum += sj;
    out.sj_min = std::fmin(out.sj_min, sj);
    out.inverted += sj <= 0;
  }
  out.sj_mean = sum / static_cast<double>(n_quads);
  for (auto sj : out.quad_sj) sum2 += (sj - out.sj_mean) * (sj - out.sj_mean);
  out.sj_std = std::sqrt(sum2 / static_cast<double>(n_quads));
  if (out.inverted)
    problem(fmt::format("{} quads have SJ <= 0 (inverted or non-convex)", out.inverted));

  // Edges: each interior edge in exactly two quads, traversed in opposite directions.
  std::int64_t over_shared = 0, bad_orientation = 0, degenerate = 0;
  for (const auto& v : mesh.quads)
    for (int i = 0; i < 4; ++i) degenerate += v[i] == v[(i + 1) % 4];  // the flip keeps these
  std::vector<std::array<std::int64_t, 2>> boundary;
  auto classify_edges = [&]<class H>() {
    std::vector<H> half;
    half.reserve(n_quads * 4);
    for (std::size_t q = 0; q < n_quads; ++q) {
      const auto v = quad(q);
      for (int i = 0; i < 4; ++i) {
        const auto a = v[i], b = v[(i + 1) % 4];
        if (a == b) continue;
        half.emplace_back(std::min(a, b), std::max(a, b), a < b);
      }
    }
    if constexpr (std::is_same_v<H, PackedHalfEdge>) {
      // Bucketed by the smaller vertex (a counting pass, then each half-edge swapped into
      // its bucket in place: no second array, which would be the peak of a small mesh),
      // then each small bucket sorted: the order of a sort of all keys, in linear time (the
      // sort of 2.3 million keys was a third of the check on the Gulf of Mexico at 2 km).
      std::vector<std::uint32_t> start(xy.size() + 1, 0);
      for (const auto& e : half) ++start[e.low() + 1];
      for (std::size_t v = 0; v < xy.size(); ++v) start[v + 1] += start[v];
      auto next = start;  // the next slot of each bucket not yet settled
      for (std::size_t v = 0; v < xy.size(); ++v)
        while (next[v] < start[v + 1]) {
          const auto b = static_cast<std::size_t>(half[next[v]].low());
          if (b == v)
            ++next[v];
          else
            std::swap(half[next[v]], half[next[b]++]);
        }
      detail::release(next);
      for (std::size_t v = 0; v < xy.size(); ++v)
        std::sort(half.begin() + start[v], half.begin() + start[v + 1]);
    } else {
      std::sort(half.begin(), half.end());
    }
    for (std::size_t i = 0; i < half.size();) {
      std::size_t j = i;
      while (j < half.size() && half[j].low() == half[i].low() && half[j].hi() == half[i].hi()) ++j;
      const auto count = j - i;
      if (count == 1)
        boundary.push_back(half[i].forward() ? std::array{half[i].low(), half[i].hi()}
                                             : std::array{half[i].hi(), half[i].low()});
      else if (count == 2 && half[i].forward() == half[i + 1].forward())
        ++bad_orientation;
      else if (count > 2)
        ++over_shared;
      i = j;
    }
  };  // the half-edges are freed before the boundary checks
  if (xy.size() < (std::size_t{1} << 31))
    classify_edges.template operator()<PackedHalfEdge>();
  else
    classify_edges.template operator()<HalfEdge>();
  // The half-edges (32 bytes a quad) go back to the system: the boundary checks below did
  // not reuse their pages (the Gulf of Mexico at 2 km: +18 MB at the process's peak).
  detail::trim_heap(out.n_vertices, kMeshTrimHeapPoints);
  if (degenerate) problem(fmt::format("{} quad edges join a vertex to itself", degenerate));
  if (over_shared) problem(fmt::format("{} edges are shared by more than two quads", over_shared));
  if (bad_orientation)
    problem(fmt::format("{} interior edges with inconsistent orientation", bad_orientation));
  out.n_boundary_edges = static_cast<std::int64_t>(boundary.size());

  std::vector<std::int32_t> valence(xy.size(), 0);
  for (const auto& v : mesh.quads)
    for (auto x : v) ++valence[x];
  std::int64_t unused = 0;
  for (auto c : valence) unused += c == 0;
  if (unused) problem(fmt::format("{} vertices are used by no quad", unused));

  if (const auto conflicts = count_boundary_conflicts(xy, boundary))
    problem(
        fmt::format("{} pairs of boundary edges cross, touch or overlap (non-conforming "
                    "edges, a T-junction or overlapping quads)",
                    conflicts));

  // Boundary loops, followed along the boundary edges (domain on their left).
  std::vector<std::uint8_t> on_boundary(xy.size(), 0);
  for (const auto& e : boundary) on_boundary[e[0]] = on_boundary[e[1]] = 1;
  const auto branching =
      walk_boundary_loops(boundary, mesh.n_vertices(), [&](std::span<const std::int64_t> loop) {
        ++out.n_boundary_loops;
        const auto n = loop.size();
        for (std::size_t i = 0; i < n; ++i)
          if (valence[loop[i]] != ideal_boundary_valence(xy[loop[(i + n - 1) % n]], xy[loop[i]],
                                                         xy[loop[(i + 1) % n]])) {
            ++out.singularities_boundary;
            out.singular_vertices.push_back({loop[i], valence[loop[i]], true});
          }
      });
  if (branching)
    problem(fmt::format("{} boundary vertices have several outgoing boundary edges", branching));
  for (std::size_t v = 0; v < xy.size(); ++v)
    if (!on_boundary[v] && valence[v] != 0 && valence[v] != 4) {
      ++out.singularities;
      out.singular_vertices.push_back({static_cast<std::int64_t>(v), valence[v], false});
    }
  std::sort(out.singular_vertices.begin(), out.singular_vertices.end(),
            [](const SingularVertex& a, const SingularVertex& b) { return a.vertex < b.vertex; });

  if (region) {
    out.has_region = true;
    Region shifted = *region;
    for (auto& p : shifted.points) p = p - origin;
    out.region_area = region_area(shifted);
    out.area_rel_diff = std::abs(out.mesh_area - out.region_area) / std::abs(out.region_area);
    if (!(out.area_rel_diff <= area_rtol))
      problem(fmt::format("the mesh area differs from the region area by {:.3g} (relative)",
                          out.area_rel_diff));
    if (out.n_boundary_loops != region->n_rings())
      problem(fmt::format("{} boundary loops for {} region rings", out.n_boundary_loops,
                          region->n_rings()));
    // Of the region as given: the rounding floor is that of the points where they were
    // placed, before the shift.
    const double tol = on_boundary_tolerance(region_bounds(*region), 1e-7);
    BoundaryDistance distance_to(shifted);
    for (std::size_t v = 0; v < xy.size(); ++v)
      if (on_boundary[v] && !distance_to.within(xy[v], tol)) ++out.boundary_vertices_off_region;
    if (out.boundary_vertices_off_region)
      problem(fmt::format("{} boundary vertices are off the region boundary",
                          out.boundary_vertices_off_region));
  }
  out.valid = out.problems.empty();
  return out;
}

}  // namespace paraquad
