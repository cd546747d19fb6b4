// Mesher step 6a: topological clean-up of a quad mesh by edge rotations and diagonal collapses,
// searched two operations deep around every irregular interior vertex (fewer singularities).
//
// Where the rows of the front meet the core lattice, the closure leaves valence-3/5
// vertices in clusters of two to a few dozen (pipe:4000: 2 707 singular vertices, 1 358 of
// valence 3 and 1 311 of valence 5, most with a singular neighbour). A single rotation or
// collapse that lowers the irregularity at once is rare there (rotate_edges finds those);
// most clusters need one neutral step first (a rotation that moves a 3-5 pair next to
// another) and then a gaining one (a collapse of a quad whose opposite corners are both 3,
// a rotation from two 5s to two 3s). So around each irregular vertex every operation of
// its neighbourhood is tried, and after each neutral one every operation again; a sequence
// is kept when it lowers Σ|valence − 4| over the interior vertices it changes and, after a
// few local Laplacian passes, no quad around it is below min(0.3, the smallest SJ there
// before). Boundary vertices never change valence and never move.
#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <cassert>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

constexpr int kCap = 12;           // most quads of a vertex whose list is edited
constexpr double kAcceptSj = 0.3;  // a change must leave its quads at least this good ...
constexpr int kRelaxPasses = 10;   // ... after these local Laplacian passes

using Quad = std::array<std::int64_t, 4>;

/// One rotation or collapse. Rotation: quads q1, q2 become n1, n2. Collapse: quad q1 goes,
/// vertex `gone` merges into `keep` (at their midpoint).
struct Op {
  bool collapse = false;
  std::int64_t q1 = -1, q2 = -1;
  Quad n1{}, n2{};
  std::int64_t keep = -1, gone = -1;
  std::array<std::int64_t, 4> changed{};  // the vertices whose quad count changes
  int gain = 0;                           // the fall of Σ|valence − 4| it brings
};

class Cleaner {
 public:
  explicit Cleaner(QuadMesh& mesh)
      : mesh_(mesh),
        base_(detail::vertex_quads(mesh)),
        slot_(mesh.coords.size(), -1),
        dead_(mesh.quads.size(), 0),
        evaluated_at_(mesh.coords.size(), -1),
        changed_at_(mesh.coords.size(), 0) {}

  std::int64_t run(int sweeps, bool search_all) {
    std::int64_t kept = 0;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      std::int64_t done = 0;
      std::vector<std::int64_t> irregular;
      for (std::int64_t v = 0; v < mesh_.n_vertices(); ++v)
        if (interior(v) && valence(v) != 0 && valence(v) != 4) irregular.push_back(v);
      for (const auto s : irregular) {
        if (valence(s) == 0 || valence(s) == 4) continue;
        // Nothing within its search's reach changed since s was last searched: the same
        // search would find nothing again (the Gulf of Mexico at 2 km: 41 000 of the 42 000
        // irregular vertices of sweeps 2-4, 2.7 of the clean-up's 4.4 s).
        if (!search_all && evaluated_at_[s] >= 0 && changed_at_[s] <= evaluated_at_[s]) continue;
        evaluated_at_[s] = commits_;
        if (improve_around(s)) ++done;
      }
      kept += done;
      if (done == 0) break;
    }
    compact();
    return kept;
  }

 private:
  // --- the quads of a vertex: the CSR of the start, or an edited copy -------------------
  struct List {
    std::array<std::int32_t, kCap> q{};
    int n = 0;
  };
  std::span<const std::int32_t> quads_of(std::int64_t v) const {
    const auto s = slot_[v];
    if (s >= 0) return {lists_[s].q.data(), static_cast<std::size_t>(lists_[s].n)};
    return {base_.quad.data() + base_.start[v],
            static_cast<std::size_t>(base_.start[v + 1] - base_.start[v])};
  }
  int valence(std::int64_t v) const { return static_cast<int>(quads_of(v).size()); }
  bool interior(std::int64_t v) const { return mesh_.vertex_tag[v] == 0; }
  static int dev(int valence) { return valence > 4 ? valence - 4 : 4 - valence; }

  // --- a journal of every change, so that a trial can be undone -------------------------
  struct QuadEntry {
    std::int64_t q;
    Quad old;
    std::uint8_t dead;
  };
  struct ListEntry {
    std::int64_t v;
    std::int32_t slot;  // -1: v had no edited list before
    List old;
  };
  struct PointEntry {
    std::int64_t v;
    Point old;
  };
  struct Mark {
    std::size_t q, l, p;
  };
  Mark mark() const { return {quad_log_.size(), list_log_.size(), point_log_.size()}; }
  void undo_to(Mark m) {
    while (quad_log_.size() > m.q) {
      const auto& e = quad_log_.back();
      mesh_.quads[e.q] = e.old;
      dead_[e.q] = e.dead;
      quad_log_.pop_back();
    }
    while (list_log_.size() > m.l) {
      const auto& e = list_log_.back();
      if (e.slot < 0) {
        // The list was made by this entry: the last one made, so the last in lists_.
        lists_.pop_back();
        slot_[e.v] = -1;
      } else {
        lists_[e.slot] = e.old;
      }
      list_log_.pop_back();
    }
    while (point_log_.size() > m.p) {
      mesh_.coords[point_log_.back().v] = point_log_.back().old;
      point_log_.pop_back();
    }
  }
  /// Keeps the trial that changed `verts` (and moved their neighbours): every vertex within
  /// kDirtyRings edges of them is searched again in the next sweep.
  void commit(const std::vector<std::int64_t>& verts) {
    quad_log_.clear();
    list_log_.clear();
    point_log_.clear();
    ++commits_;  // a vertex this search reached has changed_at_ == commits_
    auto& frontier = frontier_;
    auto& next = next_;
    frontier.clear();
    for (auto v : verts)
      if (valence(v) != 0 && changed_at_[v] != commits_)
        changed_at_[v] = commits_, frontier.push_back(v);
    for (int ring = 0; ring <= kDirtyRings && !frontier.empty(); ++ring) {
      next.clear();
      for (auto v : frontier) {
        if (ring == kDirtyRings) continue;
        for (auto q : quads_of(v)) {
          const auto& quad = mesh_.quads[q];
          const int i = corner(quad, v);
          for (const auto u : {quad[(i + 1) % 4], quad[(i + 3) % 4]})
            if (changed_at_[u] != commits_) changed_at_[u] = commits_, next.push_back(u);
        }
      }
      frontier.swap(next);
    }
  }
  void set_quad(std::int64_t q, const Quad& to, std::uint8_t dead) {
    quad_log_.push_back({q, mesh_.quads[q], dead_[q]});
    mesh_.quads[q] = to;
    dead_[q] = dead;
  }
  List& edit(std::int64_t v) {
    assert(valence(v) <= kCap);
    if (slot_[v] < 0) {
      list_log_.push_back({v, -1, {}});
      List l;
      for (auto q : quads_of(v)) l.q[l.n++] = q;
      slot_[v] = static_cast<std::int32_t>(lists_.size());
      lists_.push_back(l);
    } else {
      list_log_.push_back({v, slot_[v], lists_[slot_[v]]});
    }
    return lists_[slot_[v]];
  }
  void add_quad(std::int64_t v, std::int64_t q) {
    auto& l = edit(v);
    assert(l.n < kCap);
    l.q[l.n++] = static_cast<std::int32_t>(q);
  }
  void remove_quad(std::int64_t v, std::int64_t q) {
    auto& l = edit(v);
    auto* end = l.q.data() + l.n;
    auto* it = std::find(l.q.data(), end, q);
    if (it != end) {
      std::copy(it + 1, end, it);
      --l.n;
    }
  }
  void move_point(std::int64_t v, Point to) {
    point_log_.push_back({v, mesh_.coords[v]});
    mesh_.coords[v] = to;
  }

  // --- neighbourhoods -------------------------------------------------------------------
  /// The edge neighbours of v, ascending (on the stack up to 2 kCap: this is the clean-up's
  /// innermost call, and heap lists were a fifth of its time on the Gulf of Mexico).
  using Neighbours = boost::container::small_vector<std::int64_t, 2 * kCap>;
  Neighbours neighbours(std::int64_t v) const {
    Neighbours n;
    for (auto q : quads_of(v)) {
      const auto& quad = mesh_.quads[q];
      const int i = corner(quad, v);
      n.push_back(quad[(i + 1) % 4]);
      n.push_back(quad[(i + 3) % 4]);
    }
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }
  static int corner(const Quad& q, std::int64_t v) {
    return q[0] == v ? 0 : q[1] == v ? 1 : q[2] == v ? 2 : 3;
  }
  bool adjacent(std::int64_t a, std::int64_t b) const {
    for (auto q : quads_of(a)) {
      const auto& quad = mesh_.quads[q];
      const int i = corner(quad, a);
      if (quad[(i + 1) % 4] == b || quad[(i + 3) % 4] == b) return true;
    }
    return false;
  }

  // --- the operations -------------------------------------------------------------------
  /// Appends op to `out` when it is allowed and gains at least `at_least` (the searches
  /// want only neutral and gaining operations: most are neither, and are never copied).
  void keep_if_gaining(Op& op, int at_least, std::vector<Op>& out) const {
    if (const auto g = gain(op, at_least)) {
      op.gain = *g;
      out.push_back(op);
    }
  }
  /// The two rotations of edge (x, y), when it is interior with two quads and every vertex
  /// whose count changes is interior.
  void rotations(std::int64_t x, std::int64_t y, int at_least, std::vector<Op>& out) const {
    std::int64_t qa = -1, qb = -1;
    int ia = 0, ib = 0;
    for (auto q : quads_of(x)) {
      const auto& quad = mesh_.quads[q];
      const int i = corner(quad, x);
      if (quad[(i + 1) % 4] == y) qa = q, ia = i;
      if (quad[(i + 3) % 4] == y) qb = q, ib = i;
    }
    if (qa < 0 || qb < 0) return;
    // A = (u, v, ., .) with u = x, v = y; B = (v, u, ., .): B's corner at y comes first.
    const auto& A = mesh_.quads[qa];
    const auto& B = mesh_.quads[qb];
    const int jb = (ib + 3) % 4;  // y's corner in B
    // The hexagon h0..h5 = v, A's two others, u, B's two others.
    const std::array<std::int64_t, 6> h{y, A[(ia + 2) % 4], A[(ia + 3) % 4],
                                        x, B[(jb + 2) % 4], B[(jb + 3) % 4]};
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j)
        if (h[i] == h[j]) return;
    if (!interior(x) || !interior(y)) return;
    for (int k = 1; k <= 2; ++k) {
      const auto a = h[k], b = h[k + 3];
      if (!interior(a) || !interior(b)) continue;
      Op op;
      const Quad p{h[k], h[k + 1], h[k + 2], h[k + 3]};
      const Quad r{h[k + 3], h[(k + 4) % 6], h[(k + 5) % 6], h[k]};
      // Each new quad in the slot of the old one that shares its two untouched corners, so
      // that only x, y, a and b change lists: h1 stays with A, h4 with B.
      const bool p_has_h1 = k == 1;
      op.q1 = qa;
      op.q2 = qb;
      op.n1 = p_has_h1 ? p : r;
      op.n2 = p_has_h1 ? r : p;
      op.changed = {x, y, a, b};
      keep_if_gaining(op, at_least, out);
    }
  }
  /// The two collapses of quad q (one per diagonal), when all four corners are interior.
  void collapses(std::int64_t q, int at_least, std::vector<Op>& out) const {
    const auto& quad = mesh_.quads[q];
    for (int k = 0; k < 2; ++k) {
      const auto a = quad[k], b = quad[k + 1], c = quad[k + 2], d = quad[(k + 3) % 4];
      if (!interior(a) || !interior(b) || !interior(c) || !interior(d)) continue;
      Op op;
      op.collapse = true;
      op.q1 = q;
      op.keep = std::min(a, c);
      op.gone = std::max(a, c);
      op.changed = {a, b, c, d};
      keep_if_gaining(op, at_least, out);
    }
  }
  /// Every allowed operation around s that gains at least `at_least`: rotations of the
  /// edges at s and its neighbours, collapses of their quads; in a fixed order, into `ops`
  /// (cleared first).
  void operations_near(std::int64_t s, int at_least, std::vector<Op>& ops) {
    ops.clear();
    auto& ring = ring_;
    auto& edges = edges_;
    auto& quads = quads_;
    ring.clear();
    edges.clear();
    quads.clear();
    {
      const auto n = neighbours(s);
      ring.assign(n.begin(), n.end());
    }
    ring.push_back(s);
    std::sort(ring.begin(), ring.end());
    for (const auto x : ring) {
      for (const auto y : neighbours(x)) edges.push_back({std::min(x, y), std::max(x, y)});
      for (const auto q : quads_of(x)) quads.push_back(q);
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::sort(quads.begin(), quads.end());
    quads.erase(std::unique(quads.begin(), quads.end()), quads.end());
    for (const auto& e : edges) rotations(e[0], e[1], at_least, ops);
    for (const auto q : quads) collapses(q, at_least, ops);
  }
  /// The fall of Σ|valence − 4| an operation brings when it is at least `at_least`, or
  /// nothing when it is smaller or the operation is not allowed (a vertex left with fewer
  /// than 3 quads or more than kCap, an edge made twice). The fall, from valences alone,
  /// comes first: the searches want only neutral and gaining operations, and most are
  /// neither (the collapse's checks sort two neighbour lists).
  std::optional<int> gain(const Op& op, int at_least) const {
    if (!op.collapse) {
      const auto x = op.changed[0], y = op.changed[1], a = op.changed[2], b = op.changed[3];
      const int vx = valence(x), vy = valence(y), va = valence(a), vb = valence(b);
      if (vx <= 3 || vy <= 3 || va >= kCap || vb >= kCap) return {};
      const int g = dev(vx) + dev(vy) + dev(va) + dev(vb) -
                    (dev(vx - 1) + dev(vy - 1) + dev(va + 1) + dev(vb + 1));
      if (g < at_least) return {};
      // Every corner of both quads may have its list edited.
      for (const auto& q : {mesh_.quads[op.q1], mesh_.quads[op.q2]})
        for (auto v : q)
          if (valence(v) > kCap) return {};
      if (adjacent(a, b)) return {};
      return g;
    }
    const auto a = op.changed[0], b = op.changed[1], c = op.changed[2], d = op.changed[3];
    const int va = valence(a), vb = valence(b), vc = valence(c), vd = valence(d);
    if (vb <= 3 || vd <= 3 || vb > kCap || vd > kCap || va + vc - 2 > kCap) return {};
    const int g =
        dev(va) + dev(vb) + dev(vc) + dev(vd) - (dev(va + vc - 2) + dev(vb - 1) + dev(vd - 1));
    if (g < at_least) return {};
    // a and c share only q, and no neighbour but b and d (else an edge would be doubled).
    for (auto q : quads_of(a))
      if (q != op.q1) {
        const auto& quad = mesh_.quads[q];
        if (std::find(quad.begin(), quad.end(), c) != quad.end()) return {};
      }
    const auto na = neighbours(a), nc = neighbours(c);
    for (auto x : na)
      if (x != b && x != d && std::binary_search(nc.begin(), nc.end(), x)) return {};
    return g;
  }
  void apply(const Op& op) {
    if (!op.collapse) {
      // Lists: each of the six hexagon vertices is in the new quads it is in.
      const Quad old1 = mesh_.quads[op.q1], old2 = mesh_.quads[op.q2];
      set_quad(op.q1, op.n1, 0);
      set_quad(op.q2, op.n2, 0);
      auto has = [](const Quad& q, std::int64_t v) {
        return std::find(q.begin(), q.end(), v) != q.end();
      };
      for (const auto& [q, before, after] :
           {std::tuple{op.q1, &old1, &op.n1}, std::tuple{op.q2, &old2, &op.n2}}) {
        for (auto v : *before)
          if (!has(*after, v)) remove_quad(v, q);
        for (auto v : *after)
          if (!has(*before, v)) add_quad(v, q);
      }
      return;
    }
    const auto keep = op.keep, gone = op.gone;
    const Quad dying = mesh_.quads[op.q1];
    for (auto v : dying) remove_quad(v, op.q1);
    set_quad(op.q1, dying, 1);
    const std::vector<std::int64_t> moved(quads_of(gone).begin(), quads_of(gone).end());
    for (auto q : moved) {
      Quad to = mesh_.quads[q];
      to[corner(to, gone)] = keep;
      set_quad(q, to, 0);
      add_quad(keep, q);
      remove_quad(gone, q);
    }
    move_point(keep, 0.5 * (mesh_.coords[keep] + mesh_.coords[gone]));
  }
  /// The quads around the vertices in `verts` and their neighbours, and those vertices.
  void surroundings(const std::vector<std::int64_t>& verts, std::vector<std::int64_t>& touched,
                    std::vector<std::int64_t>& quads) const {
    touched.clear();
    quads.clear();
    for (auto v : verts) {
      if (valence(v) == 0) continue;
      touched.push_back(v);
      for (auto n : neighbours(v)) touched.push_back(n);
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (auto v : touched)
      for (auto q : quads_of(v)) quads.push_back(q);
    std::sort(quads.begin(), quads.end());
    quads.erase(std::unique(quads.begin(), quads.end()), quads.end());
  }
  double smallest_sj(const std::vector<std::int64_t>& quads) const {
    double m = INFINITY;
    for (auto q : quads) m = std::min(m, detail::quad_sj(mesh_, q));
    return m;
  }
  /// Relaxes the free vertices around `verts` and tells whether every quad there is at
  /// least `floor` (the caller undoes the trial otherwise).
  bool relaxed_well(const std::vector<std::int64_t>& verts, double floor) {
    auto& touched = touched_;
    auto& quads = relax_quads_;
    surroundings(verts, touched, quads);
    // The free vertices' neighbours, once: the passes move vertices, not edges.
    auto& start = relax_start_;
    auto& around = relax_around_;
    start.clear();
    around.clear();
    for (auto v : touched) {
      if (!interior(v)) continue;
      start.push_back(around.size());
      const auto n = neighbours(v);
      around.insert(around.end(), n.begin(), n.end());
    }
    start.push_back(around.size());
    for (int pass = 0; pass < kRelaxPasses; ++pass) {
      std::size_t k = 0;
      for (auto v : touched) {
        if (!interior(v)) continue;
        Point c{};
        for (auto i = start[k]; i < start[k + 1]; ++i) c = c + mesh_.coords[around[i]];
        move_point(v, (1.0 / static_cast<double>(start[k + 1] - start[k])) * c);
        ++k;
      }
    }
    return smallest_sj(quads) >= floor;
  }
  /// min(kAcceptSj, the smallest SJ of the quads around `verts` and their neighbours,
  /// leaving out those in `skip` (ascending)), and those quads.
  double floor_around(const std::vector<std::int64_t>& verts, std::vector<std::int64_t>& quads,
                      const std::vector<std::int64_t>& skip = {}) {
    auto& touched = touched_;
    surroundings(verts, touched, quads);
    double m = kAcceptSj;
    for (auto q : quads)
      if (!std::binary_search(skip.begin(), skip.end(), q))
        m = std::min(m, detail::quad_sj(mesh_, q));
    return std::max(m, 1e-3);
  }
  static void append(std::vector<std::int64_t>& to, const Op& op) {
    to.insert(to.end(), op.changed.begin(), op.changed.end());
  }

  /// One gaining operation, or a neutral one followed by a gaining one, around s.
  bool improve_around(std::int64_t s) {
    auto& ops = ops_;
    operations_near(s, 0, ops);
    auto& verts = verts_;
    auto& around1 = around1_;
    auto& around2 = around2_;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (ops[i].gain <= 0) continue;
      verts.clear();
      append(verts, ops[i]);
      const double floor = floor_around(verts, around1);
      const auto m = mark();
      apply(ops[i]);
      if (relaxed_well(verts, floor)) return commit(verts), true;
      undo_to(m);
    }
    auto& first = first_;
    auto& second = ops2_;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (ops[i].gain != 0) continue;
      first.clear();
      append(first, ops[i]);
      const auto m = mark();
      apply(ops[i]);
      const auto centre = valence(s) != 0 ? s : ops[i].keep;
      operations_near(centre, 1, second);
      if (second.empty()) {
        undo_to(m);
        continue;
      }
      // The floor of a pair: that of the first's surroundings before it (undone and done
      // again, only for a first operation that some gaining one can follow), and of the
      // second's quads beyond them (which the first left as they were).
      undo_to(m);
      const double floor1 = floor_around(first, around1);
      apply(ops[i]);
      for (const auto& op2 : second) {
        verts = first;
        append(verts, op2);
        const double floor = std::min(floor1, floor_around(verts, around2, around1));
        const auto m2 = mark();
        apply(op2);
        if (relaxed_well(verts, floor)) return commit(verts), true;
        undo_to(m2);
      }
      undo_to(m);
    }
    return false;
  }

  /// Drops collapsed quads and merged vertices, keeping the order of the rest (boundary
  /// vertices, which come first and never go, keep their ids).
  void compact() {
    detail::compact_mesh(
        mesh_, [&](std::int64_t v) { return valence(v) == 0 && interior(v); },
        [&](std::int64_t q) { return dead_[q] != 0; });
  }

  QuadMesh& mesh_;
  detail::VertexQuads base_;
  std::vector<std::int32_t> slot_;
  std::vector<List> lists_;
  std::vector<std::uint8_t> dead_;
  std::vector<QuadEntry> quad_log_;
  std::vector<ListEntry> list_log_;
  std::vector<PointEntry> point_log_;
  // Which searches a commit can change: a search around s reads the quads a few edges
  // from s (two operations, each reading two rings around the vertices it changes), a
  // commit writes one ring around the vertices it changes. 6 was the smallest radius that
  // left the Gulf of Mexico (2 km), key:4000 and pipe:4000 byte for byte as without the
  // skip (4 did not; CleanTopology.SkippedSearchesChangeNothing fails at 3, passes at 5).
  static constexpr int kDirtyRings = 6;
  std::vector<std::int32_t> evaluated_at_;  ///< per vertex: commits_ when last searched, or -1
  std::vector<std::int32_t> changed_at_;    ///< per vertex: the last commit that came near it
  std::int32_t commits_ = 0;
  std::vector<std::int64_t> frontier_, next_;  ///< the search's rings (kept: no allocation)
  std::vector<std::size_t> relax_start_;       ///< relaxed_well's neighbour lists (CSR)
  std::vector<std::int64_t> relax_around_;
  // The searches' working arrays, kept from one search to the next (no allocation).
  std::vector<Op> ops_, ops2_;
  std::vector<std::int64_t> ring_, quads_, verts_, first_, around1_, around2_, touched_,
      relax_quads_;
  std::vector<std::array<std::int64_t, 2>> edges_;
};

}  // namespace

std::int64_t clean_topology(QuadMesh& mesh, int sweeps, bool search_all) {
  Cleaner cleaner(mesh);
  return cleaner.run(sweeps, search_all);
}

}  // namespace paraquad
