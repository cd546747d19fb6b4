// partition_madd: repeated bisection of subdomains, each through the constrained Delaunay
// triangulation of its sampled boundary, split into circumcentre sub-triangles, merged by
// the boundary-angle rule, bisected by METIS (see madd.hpp for what follows the published
// algorithm and where it departs).
//
// Bookkeeping. Every vertex ever made lives in one global pool (region points, boundary
// subdivision points, circumcentres, separator samples); a subdomain is its boundary rings
// in pool ids; the cells of a final part are written in pool ids as soon as the bisection
// that made the part is done, and the pool is compacted at the end. A triangulation works
// in local ids (boundary vertices, interior Steiner points if any, circumcentres, separator
// samples), and its
// pieces (sub-triangles and whole triangles) form a local tessellation from which
// part_polygons gives both the sides' boundary rings and the merged groups' polygons, so
// two cells or subdomains meeting along a separator list exactly the same vertices.
#include "partition/madd.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>
#include <fmt/format.h>
#include <metis.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <numbers>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "core/error.hpp"
#include "tessellation/dual_graph.hpp"
#include "partition/part_geometry.hpp"

namespace paraquad {
namespace {

struct FaceInfo {
  int nesting = -1;      ///< number of constraints crossed from the infinite face
  std::int32_t id = -1;  ///< index among the in-domain faces
};
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<
    K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

constexpr double kPi = std::numbers::pi;
constexpr double kPhi = 0.9 * kPi / 3.0;      ///< smallest separator angle kept (≈ 54°)
constexpr double kRightMargin = kPi / 180.0;  ///< split only if every angle < 90° − 1°
constexpr double kMaxShare = 1.5;      ///< published bound: side ≤ 1.5 × target (75 % of halves)
constexpr double kAcceptSlack = 0.03;  ///< a cut is accepted when side ≤ (ub + this) × target

using Ring = std::vector<std::int64_t>;  ///< pool ids, closed implicitly

struct Subdomain {
  std::vector<Ring> rings;  ///< outer rings counter-clockwise, holes clockwise
  double weight = 0.0;
  std::int32_t budget = 1;       ///< parts still to make of it
  std::int32_t fixed_part = -1;  ///< part id given in advance (more components than parts)
  std::int64_t order = 0;        ///< creation order (ties of the queue)
};

/// One subdomain's triangulation as MADD's node graph, in local vertex ids.
struct Local {
  std::vector<Point> pt;
  std::vector<std::int64_t> global;  ///< pool id, or -1 for a vertex not in the pool yet
  std::int32_t n_boundary = 0;       ///< local ids below this are the boundary vertices
  std::vector<std::vector<std::int32_t>> boundary_nbr;  ///< ring neighbours of each
  std::vector<std::array<std::int32_t, 3>> piece;       ///< counter-clockwise triangle
  std::vector<double> piece_area;
  struct Arc {
    std::int32_t p, q;  ///< the two pieces
    std::int32_t u, v;  ///< their shared edge (local ids)
    double len, theta;  ///< its length and smallest angle with the boundary
  };
  std::vector<Arc> arcs;
};

double shoelace(const std::vector<Point>& pts, const std::int64_t* ids, std::size_t n) {
  if (n < 3) return 0.0;
  const Point o = pts[ids[0]];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) twice += cross(pts[ids[i]] - o, pts[ids[i + 1]] - o);
  return 0.5 * twice;
}

double angle_between(Point a, Point b) { return std::atan2(std::fabs(cross(a, b)), dot(a, b)); }

/// Marks every face with its nesting level (constraints crossed from the infinite face):
/// odd levels are inside the subdomain.
void mark_domains(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::deque<CDT::Edge> border;
  const auto flood = [&](CDT::Face_handle start, int level) {
    if (start->info().nesting != -1) return;
    std::deque<CDT::Face_handle> queue{start};
    while (!queue.empty()) {
      const CDT::Face_handle f = queue.front();
      queue.pop_front();
      if (f->info().nesting != -1) continue;
      f->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(CDT::Edge(f, i)))
          border.emplace_back(f, i);
        else
          queue.push_back(n);
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty()) {
    const CDT::Edge e = border.front();
    border.pop_front();
    const CDT::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) flood(n, e.first->info().nesting + 1);
  }
}

/// Smallest angle between direction d leaving boundary vertex v and the boundary edges at v.
double boundary_angle(const Local& L, std::int32_t v, Point d) {
  if (v >= L.n_boundary || L.boundary_nbr[v].empty()) return kPi / 2;
  double best = kPi;
  for (const std::int32_t w : L.boundary_nbr[v])
    best = std::min(best, angle_between(d, L.pt[w] - L.pt[v]));
  return best;
}

/// Inserts local vertices [first, last) into the triangulation in Hilbert order (no random
/// shuffle, so the triangulation of cocircular points does not depend on earlier calls);
/// vertex info = local id. Throws when a point coincides with an existing vertex.
void insert_points(CDT& cdt, const Local& L, std::int32_t first, std::int32_t last,
                   std::vector<CDT::Vertex_handle>* handles) {
  std::vector<K::Point_2> pts;
  pts.reserve(last - first);
  for (std::int32_t v = first; v < last; ++v) pts.emplace_back(L.pt[v].x, L.pt[v].y);
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  using Pmap = CGAL::Pointer_property_map<K::Point_2>::type;
  using Traits = CGAL::Spatial_sort_traits_adapter_2<K, Pmap>;
  CGAL::hilbert_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(pts)));
  CDT::Face_handle hint;
  for (const std::size_t i : order) {
    const std::size_t before = cdt.number_of_vertices();
    const CDT::Vertex_handle vh = cdt.insert(pts[i], hint);
    const auto v = static_cast<std::int32_t>(first + i);
    if (cdt.number_of_vertices() == before)
      throw InternalError(fmt::format(
          "madd: two subdomain vertices at the same point ({}, {}) (local ids {} and {})",
          L.pt[v].x, L.pt[v].y, vh->info(), v));
    vh->info() = v;
    hint = vh->face();
    if (handles) (*handles)[v] = vh;
  }
}

/// The constrained Delaunay triangulation of the subdomain's boundary points, its pieces
/// (sub-triangles of the acute triangles, whole obtuse or two-boundary-edge triangles) and
/// the arcs between pieces.
void build_local(const Subdomain& s, const std::vector<Point>& pool, double max_area, Local& L) {
  std::unordered_map<std::int64_t, std::int32_t> to_local;
  std::vector<std::vector<std::int32_t>> rings;
  for (const Ring& ring : s.rings) {
    auto& rl = rings.emplace_back();
    for (const std::int64_t g : ring) {
      const auto [it, inserted] = to_local.try_emplace(g, static_cast<std::int32_t>(L.pt.size()));
      if (inserted) {
        L.pt.push_back(pool[g]);
        L.global.push_back(g);
      }
      rl.push_back(it->second);
    }
  }
  const auto nb = static_cast<std::int32_t>(L.pt.size());
  L.n_boundary = nb;
  L.boundary_nbr.assign(nb, {});
  for (const auto& rl : rings)
    for (std::size_t j = 0; j < rl.size(); ++j) {
      L.boundary_nbr[rl[j]].push_back(rl[(j + rl.size() - 1) % rl.size()]);
      L.boundary_nbr[rl[j]].push_back(rl[(j + 1) % rl.size()]);
    }

  CDT cdt;
  std::vector<CDT::Vertex_handle> vh(nb);
  insert_points(cdt, L, 0, nb, &vh);
  try {
    for (const auto& rl : rings)
      for (std::size_t j = 0; j < rl.size(); ++j)
        cdt.insert_constraint(vh[rl[j]], vh[rl[(j + 1) % rl.size()]]);
  } catch (const std::exception& e) {
    throw InternalError(fmt::format("madd: subdomain boundary crosses itself ({})", e.what()));
  }
  if (cdt.number_of_vertices() != static_cast<std::size_t>(nb))
    throw InternalError("madd: the constrained triangulation added vertices (boundary crossings)");
  mark_domains(cdt);
  // Interior refinement (a departure, used only when the boundary-only triangulation is too
  // coarse to balance): centroids of the triangles larger than max_area, round by round.
  for (int round = 0; max_area > 0 && round < 40; ++round) {
    std::vector<Point> centroids;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (f->info().nesting % 2 != 1) continue;
      const Point a = L.pt[f->vertex(0)->info()], b = L.pt[f->vertex(1)->info()],
                  c = L.pt[f->vertex(2)->info()];
      if (0.5 * cross(b - a, c - a) > max_area) centroids.push_back((1.0 / 3.0) * (a + b + c));
    }
    if (centroids.empty()) break;
    const auto first = static_cast<std::int32_t>(L.pt.size());
    for (const Point c : centroids) {
      L.pt.push_back(c);
      L.global.push_back(-1);
      L.boundary_nbr.emplace_back();
    }
    insert_points(cdt, L, first, static_cast<std::int32_t>(L.pt.size()), nullptr);
    mark_domains(cdt);
  }

  std::vector<CDT::Face_handle> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().nesting % 2 == 1) {
      f->info().id = static_cast<std::int32_t>(faces.size());
      faces.push_back(f);
    }
  std::vector<std::int32_t> piece_of(3 * faces.size(), -1);  // per face edge i (opposite i)
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const CDT::Face_handle f = faces[fi];
    const std::array<std::int32_t, 3> t{f->vertex(0)->info(), f->vertex(1)->info(),
                                        f->vertex(2)->info()};
    const std::array<Point, 3> p{L.pt[t[0]], L.pt[t[1]], L.pt[t[2]]};
    int n_constrained = 0;
    for (int i = 0; i < 3; ++i) n_constrained += cdt.is_constrained(CDT::Edge(f, i)) ? 1 : 0;
    bool acute = n_constrained < 2;
    for (int i = 0; i < 3 && acute; ++i) {
      const Point e1 = p[(i + 1) % 3] - p[i], e2 = p[(i + 2) % 3] - p[i];
      acute = dot(e1, e2) > std::sin(kRightMargin) * norm(e1) * norm(e2);
    }
    Point o;
    std::array<double, 3> sub_area{};
    if (acute) {
      const Point b = p[1] - p[0], c = p[2] - p[0];
      const double d = 2.0 * cross(b, c), b2 = dot(b, b), c2 = dot(c, c);
      o = p[0] + Point{(c.y * b2 - b.y * c2) / d, (b.x * c2 - c.x * b2) / d};
      for (int i = 0; i < 3; ++i) {
        sub_area[i] = 0.5 * cross(p[(i + 1) % 3] - o, p[(i + 2) % 3] - o);
        acute = acute && sub_area[i] > 0.0 && std::isfinite(sub_area[i]);
      }
    }
    if (!acute) {
      const auto id = static_cast<std::int32_t>(L.piece.size());
      L.piece.push_back(t);
      const std::int64_t ids[3] = {t[0], t[1], t[2]};
      L.piece_area.push_back(shoelace(L.pt, ids, 3));
      for (int i = 0; i < 3; ++i) piece_of[3 * fi + i] = id;
      continue;
    }
    const auto oid = static_cast<std::int32_t>(L.pt.size());
    L.pt.push_back(o);
    L.global.push_back(-1);
    const auto first = static_cast<std::int32_t>(L.piece.size());
    for (int i = 0; i < 3; ++i) {
      L.piece.push_back({oid, t[(i + 1) % 3], t[(i + 2) % 3]});
      L.piece_area.push_back(sub_area[i]);
      piece_of[3 * fi + i] = first + i;
    }
    // Piece i (edge opposite corner i) and piece i + 1 share the radius to corner i + 2.
    for (int i = 0; i < 3; ++i) {
      const std::int32_t corner = t[(i + 2) % 3];
      const Point r = o - L.pt[corner];
      L.arcs.push_back(
          {first + i, first + (i + 1) % 3, oid, corner, norm(r), boundary_angle(L, corner, r)});
    }
  }
  // Arcs across the Delaunay edges (each once, from the face of smaller id).
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const CDT::Face_handle f = faces[fi];
    for (int i = 0; i < 3; ++i) {
      if (cdt.is_constrained(CDT::Edge(f, i))) continue;
      const CDT::Face_handle g = f->neighbor(i);
      if (g->info().nesting % 2 != 1 || cdt.is_infinite(g))
        throw InternalError("madd: an unconstrained edge bounds the subdomain");
      const std::int32_t gi = g->info().id;
      if (gi < static_cast<std::int32_t>(fi)) continue;
      const int j = cdt.mirror_index(f, i);
      const std::int32_t u = f->vertex((i + 1) % 3)->info(), v = f->vertex((i + 2) % 3)->info();
      const Point d = L.pt[v] - L.pt[u];
      const double theta =
          std::min(boundary_angle(L, u, d), boundary_angle(L, v, Point{-d.x, -d.y}));
      L.arcs.push_back({piece_of[3 * fi + i], piece_of[3 * gi + j], u, v, norm(d), theta});
    }
  }
}

/// Pieces merged into nodes, and the weighted graph of the nodes.
struct Grouping {
  std::vector<std::int32_t> group;  ///< per piece
  std::int32_t n = 0;
  DualGraph graph;
};

double arc_coefficient(double theta) { return 1.0 / (std::max(theta - kPhi, -0.9) + 1.0); }

Grouping group_pieces(const Local& L, bool merge_small_angles) {
  const auto np = static_cast<std::int32_t>(L.piece.size());
  std::vector<std::int32_t> parent(np);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](std::int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  if (merge_small_angles)
    for (const auto& a : L.arcs)
      if (a.theta < kPhi) {
        const std::int32_t x = find(a.p), y = find(a.q);
        if (x != y) parent[std::max(x, y)] = std::min(x, y);
      }
  Grouping G;
  G.group.assign(np, -1);
  std::vector<std::int32_t> root_group(np, -1);
  for (std::int32_t p = 0; p < np; ++p) {
    const std::int32_t r = find(p);
    if (root_group[r] < 0) root_group[r] = G.n++;
    G.group[p] = root_group[r];
  }
  DualGraph& g = G.graph;
  g.node_weight.assign(G.n, 0.0);
  g.node_boundary_length.assign(G.n, 0.0);
  for (std::int32_t p = 0; p < np; ++p) g.node_weight[G.group[p]] += L.piece_area[p];
  // Undirected arcs (low, high, arc index), summed in arc order, then both directions.
  std::vector<std::array<std::int64_t, 3>> und;
  for (std::size_t i = 0; i < L.arcs.size(); ++i) {
    const std::int32_t x = G.group[L.arcs[i].p], y = G.group[L.arcs[i].q];
    if (x != y) und.push_back({std::min(x, y), std::max(x, y), static_cast<std::int64_t>(i)});
  }
  std::sort(und.begin(), und.end());
  std::vector<std::tuple<std::int32_t, std::int32_t, double>> dir;
  for (std::size_t i = 0; i < und.size();) {
    const auto x = static_cast<std::int32_t>(und[i][0]), y = static_cast<std::int32_t>(und[i][1]);
    double w = 0.0;
    for (; i < und.size() && und[i][0] == x && und[i][1] == y; ++i) {
      const auto& a = L.arcs[und[i][2]];
      w += a.len * arc_coefficient(a.theta);
    }
    dir.emplace_back(x, y, w);
    dir.emplace_back(y, x, w);
  }
  std::sort(dir.begin(), dir.end(), [](const auto& a, const auto& b) {
    return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) < std::get<0>(b)
                                            : std::get<1>(a) < std::get<1>(b);
  });
  g.arc_start.assign(G.n + 1, 0);
  for (const auto& [x, y, w] : dir) {
    ++g.arc_start[x + 1];
    g.adjacency.push_back(y);
    g.arc_weight.push_back(w);
  }
  for (std::int32_t u = 0; u < G.n; ++u) g.arc_start[u + 1] += g.arc_start[u];
  g.arc_edge_start.assign(g.adjacency.size() + 1, 0);
  return G;
}

/// Whether node v can leave its side without disconnecting it: a BFS from one same-side
/// neighbour through same-side nodes other than v reaches all its other same-side
/// neighbours within `budget` visits (conservative: "no" when the budget runs out).
bool removable(const DualGraph& g, const std::vector<std::int32_t>& side, std::int64_t v,
               std::vector<std::uint32_t>& mark, std::uint32_t& stamp, std::size_t budget = 256) {
  std::vector<std::int64_t> targets;  // same-side neighbours, ascending (CSR order)
  for (auto a = g.arc_start[v]; a < g.arc_start[v + 1]; ++a)
    if (side[g.adjacency[a]] == side[v]) targets.push_back(g.adjacency[a]);
  if (targets.size() <= 1) return !targets.empty();  // a leaf may go; a lone node may not
  ++stamp;
  mark[v] = stamp;
  mark[targets[0]] = stamp;
  std::vector<std::int64_t> queue{targets[0]};
  std::size_t found = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int64_t u = queue[head];
    for (auto a = g.arc_start[u]; a < g.arc_start[u + 1]; ++a) {
      const std::int64_t x = g.adjacency[a];
      if (side[x] != side[v] || mark[x] == stamp) continue;
      mark[x] = stamp;
      if (std::binary_search(targets.begin(), targets.end(), x) && ++found == targets.size())
        return true;
      queue.push_back(x);
      if (queue.size() > budget) return false;
    }
  }
  return false;
}

/// Greedy rebalancing after the repair (a departure): while a side weighs more than
/// `bound` × its target, move its boundary node with the best cut gain (ties: lowest id)
/// whose move keeps that side connected and does not push the other side above its bound.
void rebalance(const DualGraph& g, double t0, double bound, std::vector<std::int32_t>& side,
               PartitionReport& rep) {
  const std::int64_t n = g.n_nodes();
  double w[2] = {0.0, 0.0};
  for (std::int64_t u = 0; u < n; ++u) w[side[u]] += g.node_weight[u];
  const double total = w[0] + w[1];
  const double target[2] = {t0 * total, (1.0 - t0) * total};
  const int heavy = w[0] / target[0] >= w[1] / target[1] ? 0 : 1, light = 1 - heavy;
  if (w[heavy] <= bound * target[heavy]) return;
  std::vector<std::uint32_t> mark(n, 0);
  std::uint32_t stamp = 0;
  const auto gain = [&](std::int64_t v) {
    double d = 0.0;
    for (auto a = g.arc_start[v]; a < g.arc_start[v + 1]; ++a)
      d += side[g.adjacency[a]] == light ? g.arc_weight[a] : -g.arc_weight[a];
    return d;
  };
  using Entry = std::pair<double, std::int64_t>;  // (gain, -id): max-heap
  std::priority_queue<Entry> heap;
  std::vector<std::uint8_t> queued(n, 0);
  const auto offer = [&](std::int64_t v) {
    if (side[v] != heavy || queued[v]) return;
    bool touches = false;
    for (auto a = g.arc_start[v]; a < g.arc_start[v + 1] && !touches; ++a)
      touches = side[g.adjacency[a]] == light;
    if (!touches) return;
    queued[v] = 1;
    heap.emplace(gain(v), -v);
  };
  std::int64_t moved = 0;
  // A cheap connectivity check first; a wide one (around islands) where that gets stuck.
  for (const std::size_t budget : {std::size_t{256}, std::size_t{1} << 15}) {
    for (std::int64_t v = 0; v < n; ++v) offer(v);
    while (!heap.empty() && w[heavy] > bound * target[heavy]) {
      const auto [gv, negv] = heap.top();
      heap.pop();
      const std::int64_t v = -negv;
      queued[v] = 0;
      if (side[v] != heavy) continue;
      if (const double now = gain(v); now != gv) {  // stale: re-queue with the current gain
        queued[v] = 1;
        heap.emplace(now, -v);
        continue;
      }
      if (w[light] + g.node_weight[v] > bound * target[light]) continue;
      if (!removable(g, side, v, mark, stamp, budget)) continue;
      side[v] = light;
      w[heavy] -= g.node_weight[v];
      w[light] += g.node_weight[v];
      ++moved;
      for (auto a = g.arc_start[v]; a < g.arc_start[v + 1]; ++a) offer(g.adjacency[a]);
    }
    if (w[heavy] <= bound * target[heavy]) break;
    while (!heap.empty()) {
      queued[-heap.top().second] = 0;
      heap.pop();
    }
  }
  rep.refine_moves += moved;
}

/// One METIS bisection of the node graph with target fraction t0 for side 0, stray pieces
/// glued back, then rebalanced towards METIS's own bound `ub`. Returns the side of every
/// node (empty when METIS fails) and, in `share`, the larger ratio of a side's weight to
/// its target weight.
std::vector<std::int32_t> bisect(const DualGraph& g, double t0, double ub, std::uint64_t seed,
                                 PartitionReport& rep, double& share) {
  share = INFINITY;
  const std::int64_t n = g.n_nodes();
  if (n < 2) return {};
  const MetisWeights mw = metis_scaled_weights(g);
  std::vector<idx_t> xadj(g.arc_start.begin(), g.arc_start.end());
  std::vector<idx_t> adjncy(g.adjacency.begin(), g.adjacency.end());
  std::vector<idx_t> vwgt(mw.node_weight.begin(), mw.node_weight.end());
  std::vector<idx_t> adjwgt(mw.arc_weight.begin(), mw.arc_weight.end());
  idx_t nvtxs = static_cast<idx_t>(n), ncon = 1, nparts = 2, objval = 0;
  real_t tp[2] = {static_cast<real_t>(t0), static_cast<real_t>(1.0 - t0)};
  tp[1] = static_cast<real_t>(1.0) - tp[0];
  real_t ubvec = static_cast<real_t>(ub);
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_OBJTYPE] = METIS_OBJTYPE_CUT;
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_SEED] = static_cast<idx_t>(seed % 2147483647u);
  std::vector<idx_t> out(n, 0);
  ++rep.metis_calls;
  if (METIS_PartGraphRecursive(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr,
                               adjwgt.data(), &nparts, tp, &ubvec, options, &objval,
                               out.data()) != METIS_OK)
    return {};
  Partition part{2, std::vector<std::int32_t>(out.begin(), out.end())};
  PartitionReport repair;
  repair_part_connectivity(g, part, &repair);
  rep.repaired_nodes += repair.repaired_nodes;
  rep.repaired_pieces += repair.repaired_pieces;
  rebalance(g, t0, ub, part.part, rep);
  double w[2] = {0.0, 0.0};
  for (std::int64_t u = 0; u < n; ++u) w[part.part[u]] += g.node_weight[u];
  const double total = w[0] + w[1];
  if (w[0] > 0 && w[1] > 0 && total > 0)
    share = std::max(w[0] / (t0 * total), w[1] / ((1.0 - t0) * total));
  return part.part;
}

class Madd {
 public:
  Madd(double h, double ub, const Context& ctx, PartitionReport& rep)
      : h_(h), ub_(ub), ctx_(ctx), rep_(rep) {}

  std::vector<Point> pool;
  std::vector<std::uint8_t> on_boundary;
  // Final cells, in pool ids.
  std::vector<std::int64_t> cell_ring_start{0}, ring_start{0}, ring_vertex;
  std::vector<std::int32_t> cell_part;
  std::int64_t loose = 0, bisections = 0;
  std::array<std::int64_t, 4> attempt_used{};  ///< bisections settled by each attempt

  std::int64_t add_vertex(Point p, bool boundary) {
    pool.push_back(p);
    on_boundary.push_back(boundary ? 1 : 0);
    return static_cast<std::int64_t>(pool.size()) - 1;
  }

  /// Processes subdomain s: with budgets n0, n1 > 0 bisects it (children with a budget
  /// above one go to `children`, the others become final parts numbered from next_part);
  /// with n1 == 0 the whole subdomain becomes the final part `part0`.
  void process(const Subdomain& s, std::int32_t n0, std::int32_t n1, std::int32_t part0,
               std::int32_t& next_part, std::vector<Subdomain>& children) {
    Local L;
    const bool split = n1 > 0;
    Grouping G;
    std::vector<std::int32_t> side;  // per group
    if (split) {
      ++bisections;
      const double t0 = static_cast<double>(n0) / (n0 + n1);
      double best_share = INFINITY;
      int best_attempt = -1;
      // The published construction first; then with interior refinement; then without the
      // small-angle merging. The first within `accept` wins, else the best balanced.
      struct Attempt {
        double max_area;
        bool merge;
      };
      const Attempt attempts[] = {{0.0, true},
                                  {s.weight / 128.0, true},
                                  {s.weight / 512.0, true},
                                  {s.weight / 512.0, false}};
      const double accept = ub_ + kAcceptSlack;
      for (int i = 0; i < static_cast<int>(std::size(attempts)); ++i) {
        Local la;
        build_local(s, pool, attempts[i].max_area, la);
        Grouping ga = group_pieces(la, attempts[i].merge);
        double share = INFINITY;
        std::vector<std::int32_t> sides = bisect(ga.graph, t0, ub_, ctx_.seed, rep_, share);
        if (!sides.empty() && share < best_share) {
          best_share = share;
          best_attempt = i;
          L = std::move(la);
          G = std::move(ga);
          side = std::move(sides);
        }
        if (best_share <= accept) break;
      }
      if (side.empty())
        throw InputError(fmt::format(
            "madd: a subdomain of area {} ({} boundary vertices) cannot be cut into {} parts: "
            "k is too large for the boundary sampling (use a smaller size h)",
            s.weight, L.n_boundary, n0 + n1));
      ++attempt_used[best_attempt];
      if (best_share > kMaxShare) ++loose;
    } else {
      build_local(s, pool, 0.0, L);
      G = group_pieces(L, true);
    }
    const auto np = static_cast<std::int32_t>(L.piece.size());
    std::vector<std::int32_t> piece_side(np, 0);
    if (split)
      for (std::int32_t p = 0; p < np; ++p) piece_side[p] = side[G.group[p]];

    // Separator samples for the next triangulations: edge (u, v), u < v → its samples.
    std::unordered_map<std::uint64_t, std::pair<std::int32_t, std::int32_t>> samples;
    const auto key = [](std::int32_t u, std::int32_t v) {
      return (static_cast<std::uint64_t>(std::min(u, v)) << 32) |
             static_cast<std::uint32_t>(std::max(u, v));
    };
    if (split && (n0 > 1 || n1 > 1))
      for (const auto& a : L.arcs) {
        if (piece_side[a.p] == piece_side[a.q]) continue;
        const long m = std::lround(a.len / h_);
        if (m < 2) continue;
        const std::int32_t u = std::min(a.u, a.v), v = std::max(a.u, a.v);
        const Point pu = L.pt[u], pv = L.pt[v];
        samples.emplace(key(u, v), std::pair{static_cast<std::int32_t>(L.pt.size()),
                                             static_cast<std::int32_t>(m - 1)});
        for (long j = 1; j < m; ++j) {
          const double t = static_cast<double>(j) / static_cast<double>(m);
          L.pt.push_back(pu + t * (pv - pu));
          L.global.push_back(-1);
        }
      }

    // The pieces as a local tessellation (separator edges expanded with their samples).
    Tessellation T;
    T.vertices = L.pt;
    T.vertex_on_boundary.assign(L.pt.size(), 0);
    T.cell_ring_start.push_back(0);
    T.ring_start.push_back(0);
    for (std::int32_t p = 0; p < np; ++p) {
      for (int j = 0; j < 3; ++j) {
        const std::int32_t a = L.piece[p][j], b = L.piece[p][(j + 1) % 3];
        T.ring_vertex.push_back(a);
        if (samples.empty()) continue;
        const auto it = samples.find(key(a, b));
        if (it == samples.end()) continue;
        const auto [first, count] = it->second;
        if (a < b)
          for (std::int32_t i = 0; i < count; ++i) T.ring_vertex.push_back(first + i);
        else
          for (std::int32_t i = count - 1; i >= 0; --i) T.ring_vertex.push_back(first + i);
      }
      T.ring_start.push_back(static_cast<std::int64_t>(T.ring_vertex.size()));
      T.cell_ring_start.push_back(static_cast<std::int64_t>(T.ring_start.size()) - 1);
      T.cell_site.push_back(-1);
      T.cell_area.push_back(L.piece_area[p]);
    }
    build_tessellation_edges(T);

    const auto to_pool = [&](std::int64_t v) {
      if (L.global[v] < 0) L.global[v] = add_vertex(L.pt[v], false);
      return L.global[v];
    };
    const std::int32_t budgets[2] = {n0, n1};
    std::int32_t side_part[2] = {part0, -1};
    if (split) {
      double weight[2] = {0.0, 0.0};
      for (std::int32_t p = 0; p < np; ++p) weight[piece_side[p]] += L.piece_area[p];
      const PartPolygons sp = part_polygons(T, Partition{2, piece_side});
      for (int sd = 0; sd < 2; ++sd) {
        if (budgets[sd] == 1) {
          side_part[sd] = next_part++;
          continue;
        }
        Subdomain child;
        child.weight = weight[sd];
        child.budget = budgets[sd];
        for (auto q = sp.part_polygon_start[sd]; q < sp.part_polygon_start[sd + 1]; ++q)
          for (auto r = sp.polygon_ring_start[q]; r < sp.polygon_ring_start[q + 1]; ++r) {
            Ring& ring = child.rings.emplace_back();
            for (auto i = sp.ring_start[r]; i < sp.ring_start[r + 1]; ++i)
              ring.push_back(to_pool(sp.ring_vertex[i]));
          }
        children.push_back(std::move(child));
      }
    }
    if (side_part[0] < 0 && side_part[1] < 0) return;
    // Final sides: one cell per merged group.
    std::vector<std::int32_t> group_side(G.n, 0);
    for (std::int32_t p = 0; p < np; ++p) group_side[G.group[p]] = piece_side[p];
    const PartPolygons gp = part_polygons(T, Partition{G.n, G.group});
    for (std::int32_t grp = 0; grp < G.n; ++grp) {
      const std::int32_t part = side_part[group_side[grp]];
      if (part < 0) continue;
      for (auto q = gp.part_polygon_start[grp]; q < gp.part_polygon_start[grp + 1]; ++q) {
        for (auto r = gp.polygon_ring_start[q]; r < gp.polygon_ring_start[q + 1]; ++r) {
          for (auto i = gp.ring_start[r]; i < gp.ring_start[r + 1]; ++i)
            ring_vertex.push_back(to_pool(gp.ring_vertex[i]));
          ring_start.push_back(static_cast<std::int64_t>(ring_vertex.size()));
        }
        cell_ring_start.push_back(static_cast<std::int64_t>(ring_start.size()) - 1);
        cell_part.push_back(part);
      }
    }
  }

 private:
  double h_, ub_;
  const Context& ctx_;
  PartitionReport& rep_;
};

/// Parts per component (Adams: one each, then to the largest weight per part).
std::vector<std::int32_t> apportion(const std::vector<double>& weight, int k) {
  std::vector<std::int32_t> parts(weight.size(), 1);
  for (int given = static_cast<int>(weight.size()); given < k; ++given) {
    std::size_t best = 0;
    for (std::size_t c = 1; c < weight.size(); ++c)
      if (weight[c] / parts[c] > weight[best] / parts[best]) best = c;
    ++parts[best];
  }
  return parts;
}

}  // namespace

MaddResult partition_madd(const Region& region, int k, const Sizing& sizing, double imbalance,
                          const Context& ctx) {
  if (k < 1) throw InputError(fmt::format("madd: -k {} must be at least 1", k));
  const double h = sizing.h;
  if (!(h > 0) || !std::isfinite(h)) throw InputError(fmt::format("madd: invalid size h = {}", h));
  if (region.n_rings() < 1) throw InputError(region.source + ": the region is empty");
  MaddResult result;
  PartitionReport& rep = result.report;
  const int levels = std::max(1, static_cast<int>(std::ceil(std::log2(static_cast<double>(k)))));
  const double ub = 1.0 + std::max(0.01, imbalance / levels);
  Madd m(h, ub, ctx, rep);

  // Region rings in pool ids, segments longer than 1.5 h subdivided.
  const std::int64_t nr = region.n_rings();
  std::vector<Ring> rings(nr);
  for (std::int64_t r = 0; r < nr; ++r) {
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    for (auto i = b; i < e; ++i) {
      const Point p = region.points[i], q = region.points[region.next_in_ring(r, i)];
      rings[r].push_back(m.add_vertex(p, true));
      const long n = std::max(1L, std::lround(distance(p, q) / h));
      for (long j = 1; j < n; ++j)
        rings[r].push_back(m.add_vertex(p + (static_cast<double>(j) / n) * (q - p), true));
    }
  }
  // Components: every outer ring with the holes whose parent it is.
  std::vector<std::int64_t> comp_of_ring(nr, -1);
  std::vector<Subdomain> comps;
  const bool nested = static_cast<std::int64_t>(region.ring_parent.size()) == nr;
  for (std::int64_t r = 0; r < nr; ++r)
    if (!region.ring_is_hole[r] || !nested) {
      if (!nested && !comps.empty()) {
        comp_of_ring[r] = 0;
        continue;
      }
      comp_of_ring[r] = static_cast<std::int64_t>(comps.size());
      comps.emplace_back();
    }
  for (std::int64_t r = 0; r < nr; ++r)
    if (comp_of_ring[r] < 0) {
      const std::int64_t parent = region.ring_parent[r];
      if (parent < 0 || comp_of_ring[parent] < 0)
        throw InternalError(fmt::format("madd: hole ring {} has no outer ring", r));
      comp_of_ring[r] = comp_of_ring[parent];
    }
  for (std::int64_t r = 0; r < nr; ++r) {
    Subdomain& c = comps[comp_of_ring[r]];
    c.rings.push_back(std::move(rings[r]));
    c.weight += ring_signed_area(region, r);
  }
  const auto nc = static_cast<std::int64_t>(comps.size());
  if (nc <= k) {
    std::vector<double> w;
    for (const auto& c : comps) w.push_back(c.weight);
    const std::vector<std::int32_t> parts = apportion(w, k);
    for (std::int64_t c = 0; c < nc; ++c) comps[c].budget = parts[c];
    if (nc > 1)
      rep.notes.push_back(fmt::format("region has {} components: each gets its own parts", nc));
  } else {
    // More components than parts: heaviest first into the lightest part.
    std::vector<std::int64_t> order(nc);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return comps[a].weight > comps[b].weight; });
    std::vector<double> load(k, 0.0);
    for (const auto c : order) {
      const auto p =
          static_cast<std::int32_t>(std::min_element(load.begin(), load.end()) - load.begin());
      comps[c].fixed_part = p;
      load[p] += comps[c].weight;
    }
    rep.notes.push_back(
        fmt::format("region has {} components for {} parts: parts hold several components", nc, k));
  }

  // Repeated bisection, the heaviest subdomain first.
  const auto lighter = [](const Subdomain& a, const Subdomain& b) {
    return a.weight != b.weight ? a.weight < b.weight : a.order > b.order;
  };
  std::priority_queue<Subdomain, std::vector<Subdomain>, decltype(lighter)> queue(lighter);
  std::int64_t order = 0;
  for (auto& c : comps) {
    c.order = order++;
    queue.push(std::move(c));
  }
  std::int32_t next_part = 0;
  std::int64_t done = 0;
  std::vector<Subdomain> children;
  while (!queue.empty()) {
    Subdomain s = queue.top();
    queue.pop();
    children.clear();
    if (s.budget == 1) {
      const std::int32_t part = s.fixed_part >= 0 ? s.fixed_part : next_part++;
      m.process(s, 1, 0, part, next_part, children);
      ++done;
    } else {
      const std::int32_t n0 = s.budget / 2, n1 = s.budget - n0;
      m.process(s, n0, n1, -1, next_part, children);
      done += (n0 == 1) + (n1 == 1);
    }
    for (auto& c : children) {
      c.order = order++;
      queue.push(std::move(c));
    }
    ctx.progress("madd", std::min(1.0, static_cast<double>(done) / k));
  }

  // The tessellation: used pool vertices, in pool order.
  std::vector<std::int64_t> new_id(m.pool.size(), -1);
  for (const auto v : m.ring_vertex) new_id[v] = 0;
  Tessellation& t = result.tessellation;
  for (std::size_t v = 0; v < m.pool.size(); ++v)
    if (new_id[v] == 0) {
      new_id[v] = t.n_vertices();
      t.vertices.push_back(m.pool[v]);
      t.vertex_on_boundary.push_back(m.on_boundary[v]);
    }
  t.ring_start = m.ring_start;
  t.cell_ring_start = m.cell_ring_start;
  t.ring_vertex.reserve(m.ring_vertex.size());
  for (const auto v : m.ring_vertex) t.ring_vertex.push_back(new_id[v]);
  const auto n_cells = static_cast<std::int64_t>(m.cell_part.size());
  t.cell_site.assign(n_cells, -1);
  for (std::int64_t c = 0; c < n_cells; ++c) {
    double area = 0.0;
    for (auto r = t.cell_ring_start[c]; r < t.cell_ring_start[c + 1]; ++r)
      area += shoelace(t.vertices, t.ring_vertex.data() + t.ring_start[r],
                       static_cast<std::size_t>(t.ring_start[r + 1] - t.ring_start[r]));
    t.cell_area.push_back(area);
  }
  build_tessellation_edges(t);
  result.partition.k = k;
  result.partition.part = m.cell_part;

  if (m.bisections > m.attempt_used[0])
    rep.notes.push_back(fmt::format(
        "{} bisections: {} on the boundary-only triangulation, {} / {} with interior points "
        "(triangles above 1/128 / 1/512 of the subdomain), {} also without small-angle merging",
        m.bisections, m.attempt_used[0], m.attempt_used[1], m.attempt_used[2], m.attempt_used[3]));
  if (m.loose > 0)
    rep.notes.push_back(fmt::format("{} bisections left the larger side above 75 %", m.loose));
  if (rep.repaired_nodes > 0)
    rep.notes.push_back(
        fmt::format("region growing moved {} nodes ({} pieces) to keep sides connected",
                    rep.repaired_nodes, rep.repaired_pieces));
  const DualGraph graph = build_dual_graph(t);
  measure_partition(graph, result.partition, imbalance, rep);
  for (const auto& note : rep.notes) ctx.log("madd: " + note);
  return result;
}

}  // namespace paraquad
