// Subregion pass: separators laid along the lattice the parts share (issue 25,
// pipeline/subregions_detail.hpp, align_curves_to_lattice). Where a separator runs through
// open water, each part's mesher would start rows of its own front along it and meet its
// core lattice in a seam of irregular vertices; laid along the lines of the one lattice
// every part lays (MeshOptions::lattice_frame), at its spacing, both parts' cores are that
// lattice up to the separator and the merged mesh has no seam there.
#include <algorithm>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <vector>

#include "pipeline/subregions_detail.hpp"

namespace paraquad::subregions_detail {
namespace {

using Node = std::array<std::int64_t, 2>;  // lattice indices (i, j)

std::int64_t manhattan(const Node& a, const Node& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]);
}
std::int64_t colour(const Node& a) { return ((a[0] + a[1]) % 2 + 2) % 2; }

/// A 4-connected path of lattice nodes from a to b along the chain `via` (a's point, the
/// points between, b's point): the nodes nearest to points every h/4 along it, diagonal
/// steps given the corner nearer to the chain, loops cut out. Simple, from a to b.
std::vector<Node> staircase(const LatticeFrame& f, const std::vector<Point>& via, Node a, Node b) {
  std::vector<Node> path{a};
  std::map<Node, std::size_t> at{{a, 0}};
  auto append = [&](const Node& n) {
    if (const auto it = at.find(n); it != at.end()) {
      // A loop: back to where the path was at n.
      for (std::size_t k = it->second + 1; k < path.size(); ++k) at.erase(path[k]);
      path.resize(it->second + 1);
      return;
    }
    at.emplace(n, path.size());
    path.push_back(n);
  };
  auto step_to = [&](const Node& n, Point q) {
    const Node last = path.back();
    const std::int64_t di = n[0] - last[0], dj = n[1] - last[1];
    if (di == 0 && dj == 0) return;
    if (std::abs(di) + std::abs(dj) == 1) return append(n);
    // Further than one step (a diagonal): through the corner nearer to q, one step at a time.
    std::int64_t ci = last[0], cj = last[1];
    while (ci != n[0] || cj != n[1]) {
      const Node by_i{ci + (n[0] > ci) - (n[0] < ci), cj};
      const Node by_j{ci, cj + (n[1] > cj) - (n[1] < cj)};
      Node next;
      if (by_i == Node{ci, cj})
        next = by_j;
      else if (by_j == Node{ci, cj})
        next = by_i;
      else
        next = distance(f.node(by_i[0], by_i[1]), q) <= distance(f.node(by_j[0], by_j[1]), q)
                   ? by_i
                   : by_j;
      append(next);
      ci = path.back()[0], cj = path.back()[1];
    }
  };
  const double step = 0.25 * f.h;
  for (std::size_t k = 1; k < via.size(); ++k) {
    const Point p = via[k - 1], q = via[k];
    const auto n =
        std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(distance(p, q) / step)));
    for (std::int64_t s = 1; s <= n; ++s) {
      const Point x = s == n ? q : p + (static_cast<double>(s) / static_cast<double>(n)) * (q - p);
      Node m;
      f.nearest(x, m[0], m[1]);
      step_to(m, x);
    }
  }
  step_to(b, via.back());
  // Detours one step off a line (the samples of a separator along a lattice line fall
  // either side of it by rounding): a, a + v, a + v + u, …, a + v + m·u, a + m·u becomes
  // a, a + u, …, a + m·u (two nodes fewer: the parity stays) where the line is free.
  for (bool again = true; again;) {
    again = false;
    for (std::size_t k = 0; k + 3 < path.size() && !again; ++k) {
      const Node a = path[k];
      const Node v{path[k + 1][0] - a[0], path[k + 1][1] - a[1]};
      if (std::abs(v[0]) + std::abs(v[1]) != 1) continue;
      const Node u{path[k + 2][0] - path[k + 1][0], path[k + 2][1] - path[k + 1][1]};
      if (u[0] * v[0] + u[1] * v[1] != 0) continue;
      std::size_t e = k + 2;  // path[e] = a + v + m·u
      while (e + 1 < path.size() && path[e + 1][0] - path[e][0] == u[0] &&
             path[e + 1][1] - path[e][1] == u[1])
        ++e;
      if (e + 1 >= path.size()) continue;
      const Node back{path[e + 1][0] - path[e][0], path[e + 1][1] - path[e][1]};
      if (back[0] != -v[0] || back[1] != -v[1]) continue;
      const auto m = static_cast<std::int64_t>(e - k - 1);
      std::vector<Node> line;
      for (std::int64_t t = 1; t < m; ++t) line.push_back({a[0] + t * u[0], a[1] + t * u[1]});
      const bool free = std::none_of(line.begin(), line.end(), [&](const Node& n) {
        return std::find(path.begin(), path.end(), n) != path.end();
      });
      if (!free) continue;
      std::vector<Node> next(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      next.insert(next.end(), line.begin(), line.end());
      next.insert(next.end(), path.begin() + static_cast<std::ptrdiff_t>(e) + 1, path.end());
      path = std::move(next);
      again = true;
    }
  }
  return path;
}

/// One way to leave a curve's kept end part onto the lattice: the curve's nodes 0 … keep
/// stay, then the lattice path starts at `node` (from the end itself when keep is −1: a
/// junction moved onto the lattice).
struct EndChoice {
  std::int64_t keep = -1;
  Node node{};
  double cost = 0;
};

/// A chord of a curve: its ends, the curve, its index along it, and whether the curve is
/// one being laid (only those are tested).
struct Chord {
  Point a, b;
  std::size_t curve, index;
  bool laid;
};

/// The laid curves (ascending, each once) with a chord that crosses or touches a chord of
/// another curve, or a chord of its own that is not next to it, by exact predicates:
/// chords sharing an end (a junction, a neighbour) count only when they overlap.
std::vector<std::size_t> crossing_laid_curves(const std::vector<Chord>& chords) {
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  std::vector<std::pair<BBox, std::size_t>> boxes;
  boxes.reserve(chords.size());
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const Chord& g = chords[i];
    boxes.emplace_back(BBox(BPoint(std::min(g.a.x, g.b.x), std::min(g.a.y, g.b.y)),
                            BPoint(std::max(g.a.x, g.b.x), std::max(g.a.y, g.b.y))),
                       i);
  }
  const bgi::rtree<std::pair<BBox, std::size_t>, bgi::rstar<16>> tree(boxes);
  auto same = [](Point p, Point q) { return p.x == q.x && p.y == q.y; };
  std::vector<std::size_t> out;
  std::vector<std::pair<BBox, std::size_t>> hits;
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const Chord& g = chords[i];
    if (!g.laid || (!out.empty() && out.back() == g.curve)) continue;
    hits.clear();
    tree.query(bgi::intersects(boxes[i].first), std::back_inserter(hits));
    for (const auto& [box, j] : hits) {
      const Chord& o = chords[j];
      if (j == i) continue;
      if (o.curve == g.curve && (o.index + 1 == g.index || g.index + 1 == o.index)) continue;
      const bool sa = same(g.a, o.a) || same(g.a, o.b), sb = same(g.b, o.a) || same(g.b, o.b);
      bool cross;
      if (sa && sb) {
        cross = true;  // the same chord twice
      } else if (sa || sb) {
        const Point p = sa ? g.a : g.b, q = sa ? g.b : g.a;
        cross = overlap_at_shared_end(p, q, same(o.a, p) ? o.b : o.a);
      } else {
        cross = segments_meet(g.a, g.b, o.a, o.b);
      }
      if (cross) {
        out.push_back(g.curve);
        break;
      }
    }
  }
  return out;
}

/// The end node `id` where the curve will have it: a moved junction's lattice node.
Point end_point(std::int64_t id, const std::map<std::int64_t, Node>& moved,
                const std::vector<Point>& node, const LatticeFrame& f) {
  const auto it = moved.find(id);
  return it == moved.end() ? node[id] : f.node(it->second[0], it->second[1]);
}

/// Appends to `pts` (its last point the curve's end) `keep` points at equal steps on the
/// straight line from it to lattice node `first` (exclusive).
void straight_run(std::vector<Point>& pts, std::int64_t keep, const LatticeFrame& f,
                  const Node& first) {
  const Point e = pts.back(), a = f.node(first[0], first[1]);
  for (std::int64_t k = 1; k <= keep; ++k)
    pts.push_back(e + (static_cast<double>(k) / static_cast<double>(keep + 1)) * (a - e));
}

/// Per curve: its nodes' depth (clear of the boundary by `depth`), the run of deep nodes
/// [first_deep, last_deep] when they are one run of three or more (then `eligible`), and
/// the junctions inside the region with the curves ending there (curve, end 0 or 1).
struct DeepRuns {
  std::vector<std::int64_t> first_deep, last_deep;
  std::vector<std::uint8_t> eligible;
  std::map<std::int64_t, std::vector<std::pair<std::size_t, int>>> junction_curves;
};

DeepRuns deep_runs(const std::vector<std::vector<std::int64_t>>& curve_nodes, const Subregions& out,
                   const BoundaryIndex& boundary, double depth) {
  const auto n_curves = curve_nodes.size();
  DeepRuns d;
  d.first_deep.assign(n_curves, -1);
  d.last_deep.assign(n_curves, -1);
  d.eligible.assign(n_curves, 0);
  for (std::size_t c = 0; c < n_curves; ++c) {
    const auto& nodes = curve_nodes[c];
    if (nodes.size() < 2 || nodes.front() == nodes.back()) continue;  // vanished or closed
    for (int end = 0; end < 2; ++end) {
      const auto id = end == 0 ? nodes.front() : nodes.back();
      if (out.node_tag[id] == 0) d.junction_curves[id].emplace_back(c, end);
    }
    std::int64_t a = -1, b = -1;
    bool one_run = true;
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      if (!boundary.clear_of(out.node[nodes[j]], depth)) continue;
      if (a < 0)
        a = static_cast<std::int64_t>(j);
      else if (b != static_cast<std::int64_t>(j) - 1)
        one_run = false;
      b = static_cast<std::int64_t>(j);
    }
    if (a < 0 || !one_run || b - a < 2) continue;
    d.first_deep[c] = a, d.last_deep[c] = b;
    d.eligible[c] = 1;
  }
  return d;
}

/// The junctions that move onto the lattice: each one not `pinned` whose curves are all
/// eligible and deep from it, onto its nearest node of colour 0 within 1.6 h that no
/// junction before it took (two junctions a step apart, where four parts meet, each get
/// their own); else it stays.
std::map<std::int64_t, Node> junction_nodes(
    const DeepRuns& d, const std::vector<std::uint8_t>& eligible,
    const std::map<std::int64_t, std::uint8_t>& pinned,
    const std::vector<std::vector<std::int64_t>>& curve_nodes, const Subregions& out,
    const LatticeFrame& frame) {
  const double h = frame.h;
  std::map<std::int64_t, Node> moved;
  for (const auto& [id, list] : d.junction_curves) {
    if (pinned.count(id)) continue;
    bool all = true;
    for (const auto& [c, end] : list) {
      const auto last = static_cast<std::int64_t>(curve_nodes[c].size()) - 1;
      all = all && eligible[c] && (end == 0 ? d.first_deep[c] == 0 : d.last_deep[c] == last);
    }
    if (!all) continue;
    Node centre;
    frame.nearest(out.node[id], centre[0], centre[1]);
    std::vector<std::pair<double, Node>> near;
    for (std::int64_t di = -2; di <= 2; ++di)
      for (std::int64_t dj = -2; dj <= 2; ++dj) {
        const Node n{centre[0] + di, centre[1] + dj};
        const double dist = distance(frame.node(n[0], n[1]), out.node[id]);
        if (colour(n) == 0 && dist <= 1.6 * h) near.emplace_back(dist, n);
      }
    std::sort(near.begin(), near.end());
    const auto free = std::find_if(near.begin(), near.end(), [&](const auto& dn) {
      return std::none_of(moved.begin(), moved.end(),
                          [&](const auto& kv) { return kv.second == dn.second; });
    });
    if (free != near.end()) moved.emplace(id, free->second);
  }
  return moved;
}

/// The ways to leave each end of curve `nodes` (its deep run [first_deep, last_deep]) onto
/// the lattice: from a moved junction itself, or from the first or second deep node from
/// that end, the nodes before it kept (or all but the last of them) and joined to a lattice
/// node within 1.5 h of it by a straight run of equal chords, each at least min_chord and
/// at most max_chord h; the cost: the chords' departure from h plus half the node's offset,
/// in h.
std::array<std::vector<EndChoice>, 2> end_choices(const std::vector<std::int64_t>& nodes,
                                                  std::int64_t first_deep, std::int64_t last_deep,
                                                  const std::map<std::int64_t, Node>& moved,
                                                  const Subregions& out, const LatticeFrame& frame,
                                                  const LatticePolicy& policy) {
  const double h = frame.h;
  const auto m = static_cast<std::int64_t>(nodes.size()) - 1;
  std::array<std::vector<EndChoice>, 2> options;
  for (int end = 0; end < 2; ++end) {
    const auto id = end == 0 ? nodes.front() : nodes.back();
    auto at = [&](std::int64_t j) { return end == 0 ? nodes[j] : nodes[m - j]; };
    if (const auto it = moved.find(id); it != moved.end()) {
      options[end].push_back({-1, it->second, 0.0});
      continue;
    }
    const std::int64_t deep = end == 0 ? first_deep : m - last_deep;
    for (std::int64_t s = std::max<std::int64_t>(deep, 1);
         s <= std::max<std::int64_t>(deep, 1) + 1 && s < m; ++s) {
      Node centre;
      frame.nearest(out.node[at(s)], centre[0], centre[1]);
      for (std::int64_t keep = s - 1; keep >= std::max<std::int64_t>(0, s - 2); --keep)
        for (std::int64_t di = -2; di <= 2; ++di)
          for (std::int64_t dj = -2; dj <= 2; ++dj) {
            const Node n{centre[0] + di, centre[1] + dj};
            const Point q = frame.node(n[0], n[1]);
            const double off = distance(q, out.node[at(s)]);
            if (off > 1.5 * h) continue;
            const double chord = distance(out.node[at(0)], q) / static_cast<double>(keep + 1);
            if (chord < policy.min_chord * h || chord > policy.max_chord * h) continue;
            options[end].push_back({keep, n, std::abs(chord - h) / h + 0.5 * off / h});
          }
    }
  }
  return options;
}

/// The cheapest pair of end choices for a curve of m segments whose paths are at least two
/// steps long and whose kept parts do not overlap, its segment count even unless
/// `odd_allowed`; false when there is none.
bool cheapest_ends(const std::array<std::vector<EndChoice>, 2>& options, std::int64_t m,
                   bool odd_allowed, EndChoice& best0, EndChoice& best1) {
  bool found = false;
  double best_cost = INFINITY;
  for (const auto& e0 : options[0])
    for (const auto& e1 : options[1]) {
      const std::int64_t kept = (e0.keep + 1) + (e1.keep + 1);
      if (!odd_allowed && (kept + manhattan(e0.node, e1.node)) % 2 != 0) continue;
      if (manhattan(e0.node, e1.node) < 2) continue;
      if (e0.keep + e1.keep + 2 > m) continue;  // the kept parts overlap
      if (e0.cost + e1.cost < best_cost)
        best_cost = e0.cost + e1.cost, best0 = e0, best1 = e1, found = true;
    }
  return found;
}

/// Where two paths meet in a corner node (two curves leaving a junction close together),
/// the later one turns through the corner's other node when nothing uses that one.
void turn_shared_corners(std::vector<std::vector<Node>>& paths,
                         const std::vector<std::uint8_t>& eligible,
                         const std::map<std::int64_t, Node>& moved) {
  std::map<Node, int> used;
  for (const auto& [id, n] : moved) ++used[n];
  for (std::size_t c = 0; c < paths.size(); ++c)
    if (eligible[c])
      for (const Node& n : paths[c]) ++used[n];
  for (std::size_t c = 0; c < paths.size(); ++c) {
    if (!eligible[c]) continue;
    auto& path = paths[c];
    for (std::size_t k = 1; k + 1 < path.size(); ++k) {
      if (used[path[k]] < 2) continue;
      const Node& a = path[k - 1];
      const Node& b = path[k + 1];
      if (std::abs(a[0] - b[0]) != 1 || std::abs(a[1] - b[1]) != 1) continue;
      const Node other{a[0] + b[0] - path[k][0], a[1] + b[1] - path[k][1]};
      if (const auto it = used.find(other); it != used.end() && it->second > 0) continue;
      --used[path[k]];
      path[k] = other;
      ++used[other];
    }
  }
}

/// Per curve, 1 when its path shares a lattice node with an earlier curve's (a moved
/// junction on its own curves excepted) or holds a node a junction moves onto.
std::vector<std::uint8_t> shared_node_conflicts(const std::vector<std::vector<Node>>& paths,
                                                const std::vector<std::array<EndChoice, 2>>& ends,
                                                const std::vector<std::uint8_t>& eligible,
                                                const std::map<std::int64_t, Node>& moved) {
  std::map<Node, std::size_t> owner;
  std::vector<std::uint8_t> conflict(paths.size(), 0);
  for (std::size_t c = 0; c < paths.size(); ++c) {
    if (!eligible[c]) continue;
    for (std::size_t k = 0; k < paths[c].size(); ++k) {
      const bool junction =
          (k == 0 && ends[c][0].keep < 0) || (k + 1 == paths[c].size() && ends[c][1].keep < 0);
      if (junction) continue;
      const auto [it, fresh] = owner.emplace(paths[c][k], c);
      if (!fresh) conflict[c] = 1;  // the later of the two
    }
  }
  for (const auto& [id, n] : moved)
    if (const auto it = owner.find(n); it != owner.end()) conflict[it->second] = 1;
  return conflict;
}

/// Lays the curves: moved junctions onto their nodes, each eligible curve's inner nodes
/// replaced by new nodes at its `laid` points (the unused ones dropped); counts them in
/// `out`. Returns per curve 1 when it was laid.
std::vector<std::uint8_t> lay_curves(const std::map<std::int64_t, Node>& moved,
                                     const std::vector<std::uint8_t>& eligible,
                                     const std::vector<std::vector<Point>>& laid,
                                     const LatticeFrame& frame,
                                     std::vector<std::int64_t>& vertex_node,
                                     std::vector<std::vector<std::int64_t>>& curve_nodes,
                                     Subregions& out) {
  const auto n_curves = curve_nodes.size();
  for (const auto& [id, n] : moved) out.node[id] = frame.node(n[0], n[1]);
  std::vector<std::uint8_t> is_laid(n_curves, 0);
  for (std::size_t c = 0; c < n_curves; ++c) {
    if (!eligible[c]) continue;
    auto& nodes = curve_nodes[c];
    std::vector<std::int64_t> now{nodes.front()};
    for (std::size_t k = 1; k + 1 < laid[c].size(); ++k)
      now.push_back(add_node(out, laid[c][k], 0, true));
    now.push_back(nodes.back());
    nodes = std::move(now);
    is_laid[c] = 1;
    if ((laid[c].size() - 1) % 2 != 0) ++out.lattice_odd_curves;
  }
  const auto n_laid = std::count(is_laid.begin(), is_laid.end(), 1);
  out.lattice_curves += n_laid;
  out.lattice_junctions += static_cast<std::int64_t>(moved.size());
  if (n_laid > 0) drop_unused_nodes(out, vertex_node, curve_nodes);
  return is_laid;
}

}  // namespace

std::vector<std::uint8_t> align_curves_to_lattice(
    const Region& region, std::vector<std::int64_t>& vertex_node,
    std::vector<std::vector<std::int64_t>>& curve_nodes, const LatticeFrame& frame,
    const LatticePolicy& policy, const std::vector<std::uint8_t>& odd_allowed, Subregions& out) {
  const double h = frame.h;
  const auto n_curves = curve_nodes.size();
  if (!(h > 0) || n_curves == 0) return std::vector<std::uint8_t>(n_curves, 0);
  const BoundaryIndex boundary(region);
  DeepRuns runs = deep_runs(curve_nodes, out, boundary, policy.deep * h);
  const auto& first_deep = runs.first_deep;
  const auto& last_deep = runs.last_deep;
  auto& eligible = runs.eligible;
  // A junction moves onto the lattice (its nearest node of colour 0, so that every curve
  // between two moved junctions has an even number of lattice steps) only when every curve
  // there is laid from it; `pinned` junctions stay where they are.
  std::map<std::int64_t, Node> moved;
  std::map<std::int64_t, std::uint8_t> pinned;
  std::vector<std::vector<Node>> paths(n_curves);
  std::vector<std::vector<Point>> laid(n_curves);  // each laid curve's points, ends included
  const BoundaryNodeIndex boundary_nodes(out);
  std::vector<std::array<EndChoice, 2>> ends(n_curves);
  for (;;) {
    moved = junction_nodes(runs, eligible, pinned, curve_nodes, out, frame);
    bool changed = false;
    // Each curve's path: its ends onto the lattice, the parity of the whole even (or free
    // between two coastal parts).
    for (std::size_t c = 0; c < n_curves && !changed; ++c) {
      if (!eligible[c]) continue;
      const auto& nodes = curve_nodes[c];
      const auto m = static_cast<std::int64_t>(nodes.size()) - 1;
      const auto options =
          end_choices(nodes, first_deep[c], last_deep[c], moved, out, frame, policy);
      EndChoice best0, best1;
      const bool found = cheapest_ends(options, m, odd_allowed[c] != 0, best0, best1);
      if (!found) {
        eligible[c] = 0;
        changed = true;
        break;
      }
      ends[c] = {best0, best1};
      // The chain the path follows: its two lattice ends and the curve's nodes between.
      std::vector<Point> via{frame.node(best0.node[0], best0.node[1])};
      for (std::int64_t j = best0.keep + 2; j <= m - best1.keep - 2; ++j)
        via.push_back(out.node[nodes[j]]);
      via.push_back(frame.node(best1.node[0], best1.node[1]));
      paths[c] = staircase(frame, via, best0.node, best1.node);
    }
    if (changed) continue;
    // Conflicts: a lattice node on two curves (but a moved junction on its own curves), a
    // path node too near the boundary or within min_clearance·h of a node that stays.
    turn_shared_corners(paths, eligible, moved);
    std::vector<std::uint8_t> conflict = shared_node_conflicts(paths, ends, eligible, moved);
    // The nodes that stay (moved junctions where they go): every node but the inner ones of
    // the laid curves.
    std::vector<std::uint8_t> replaced(out.node.size(), 0);
    for (std::size_t c = 0; c < n_curves; ++c)
      if (eligible[c])
        for (std::size_t j = 1; j + 1 < curve_nodes[c].size(); ++j) replaced[curve_nodes[c][j]] = 1;
    std::vector<Point> staying;
    std::vector<std::int64_t> staying_id;
    for (std::size_t id = 0; id < out.node.size(); ++id) {
      if (replaced[id]) continue;
      const auto it = moved.find(static_cast<std::int64_t>(id));
      staying.push_back(it == moved.end() ? out.node[id]
                                          : frame.node(it->second[0], it->second[1]));
      staying_id.push_back(static_cast<std::int64_t>(id));
    }
    const NodeGrid grid(staying, h);
    auto clear_of_staying = [&](Point p, std::int64_t skip) {
      return grid.all_near(p, [&](std::int64_t g) {
        return staying_id[g] == skip || !(distance(staying[g], p) < policy.min_clearance * h);
      });
    };
    // A moved junction too near a node that stays stays itself.
    for (const auto& [id, n] : moved)
      if (!clear_of_staying(frame.node(n[0], n[1]), id)) pinned[id] = 1, changed = true;
    if (changed) continue;
    // Each curve as it would be laid: its ends, the straight runs and the path.
    std::vector<Point> inner;           // every laid curve's inner points
    std::vector<std::size_t> inner_of;  // ... and their curve
    for (std::size_t c = 0; c < n_curves; ++c) {
      if (!eligible[c] || conflict[c]) continue;
      const auto& nodes = curve_nodes[c];
      const std::int64_t keep0 = ends[c][0].keep, keep1 = ends[c][1].keep;
      const auto& path = paths[c];
      const auto m = static_cast<std::int64_t>(nodes.size()) - 1;
      // The curve's points: straight runs from its ends to the path, or (`straight` false)
      // its own first nodes there.
      auto build = [&](bool straight) {
        std::vector<Point> pts{end_point(nodes.front(), moved, out.node, frame)};
        if (keep0 >= 0) {
          if (straight)
            straight_run(pts, keep0, frame, path.front());
          else
            for (std::int64_t j = 1; j <= keep0; ++j) pts.push_back(out.node[nodes[j]]);
          pts.push_back(frame.node(path.front()[0], path.front()[1]));
        }
        for (std::size_t k = 1; k + 1 < path.size(); ++k)
          pts.push_back(frame.node(path[k][0], path[k][1]));
        std::vector<Point> tail{end_point(nodes.back(), moved, out.node, frame)};
        if (keep1 >= 0) {
          pts.push_back(frame.node(path.back()[0], path.back()[1]));
          if (straight)
            straight_run(tail, keep1, frame, path.back());
          else
            for (std::int64_t j = 1; j <= keep1; ++j) tail.push_back(out.node[nodes[m - j]]);
        }
        pts.insert(pts.end(), tail.rbegin(), tail.rend());
        return pts;
      };
      auto fits = [&](const std::vector<Point>& pts) {
        // Inner points: the path's deep enough, every one clear of the nodes that stay.
        const auto n_pts = static_cast<std::int64_t>(pts.size());
        for (std::int64_t k = 1; k + 1 < n_pts; ++k) {
          const bool on_path = k > keep0 && k < n_pts - 1 - keep1;
          if (on_path && !boundary.clear_of(pts[k], policy.min_depth * h)) return false;
          if (!clear_of_staying(pts[k], -1)) return false;
        }
        // The chords from the ends to the path cross no region segment (the one at the end
        // tested short of it).
        for (int end = 0; end < 2; ++end) {
          const auto keep = end == 0 ? keep0 : keep1;
          for (std::int64_t k = 0; k <= keep; ++k) {
            const std::size_t i = end == 0 ? static_cast<std::size_t>(k)
                                           : pts.size() - 1 - static_cast<std::size_t>(k);
            const std::size_t j = end == 0 ? i + 1 : i - 1;
            if (distance(pts[i], pts[j]) < 0.25 * h) return false;
            const Point from = k == 0 ? pts[i] + 1e-7 * (pts[j] - pts[i]) : pts[i];
            if (boundary.crosses(from, pts[j], -1)) return false;
          }
        }
        // No boundary node between the curve as it was and as it would be laid.
        std::vector<Point> swept = pts;
        for (std::size_t j = nodes.size(); j-- > 0;) swept.push_back(out.node[nodes[j]]);
        return !boundary_nodes.holds_node(swept, nodes.front(), nodes.back());
      };
      auto& pts = laid[c];
      pts = build(true);
      if (!fits(pts) && (keep0 > 0 || keep1 > 0)) pts = build(false);
      if (!fits(pts)) {
        conflict[c] = 1;
        continue;
      }
      for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
        inner.push_back(pts[k]);
        inner_of.push_back(c);
      }
    }
    // Two laid curves' inner points too near each other: the later one stays.
    const NodeGrid inner_grid(inner, h);
    for (std::size_t g = 0; g < inner.size(); ++g) {
      const auto c = inner_of[g];
      if (conflict[c]) continue;
      const bool clear = inner_grid.all_near(inner[g], [&](std::int64_t o) {
        return inner_of[o] >= c || !(distance(inner[o], inner[g]) < policy.min_clearance * h);
      });
      if (!clear) conflict[c] = 1;
    }
    // No chord of a laid curve crosses another of its own or any other curve's chord (the
    // other curve laid or as it is).
    {
      std::vector<Chord> chords;
      for (std::size_t c = 0; c < n_curves; ++c) {
        const bool as_laid = eligible[c] && !conflict[c];
        const auto n = as_laid ? laid[c].size() : curve_nodes[c].size();
        for (std::size_t j = 0; j + 1 < n; ++j) {
          const Point a = as_laid ? laid[c][j] : out.node[curve_nodes[c][j]];
          const Point b = as_laid ? laid[c][j + 1] : out.node[curve_nodes[c][j + 1]];
          if (a.x == b.x && a.y == b.y) continue;  // a vanished curve
          chords.push_back({a, b, c, j, as_laid});
        }
      }
      for (const std::size_t c : crossing_laid_curves(chords)) conflict[c] = 1;
    }
    for (std::size_t c = 0; c < n_curves; ++c)
      if (conflict[c]) eligible[c] = 0, changed = true;
    if (!changed) break;
  }
  return lay_curves(moved, eligible, laid, frame, vertex_node, curve_nodes, out);
}

}  // namespace paraquad::subregions_detail
