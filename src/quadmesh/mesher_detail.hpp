// paraquad — internals of the quad mesher, shared by its steps (not a public header).
#pragma once

#include <algorithm>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <climits>
#include <cmath>
#include <cstdint>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "quadmesh/boundary_index.hpp"
#include "quadmesh/lattice_frame.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad::detail {

/// Frees a container's memory now (`v = {}` would assign an empty initializer list and keep
/// the capacity).
template <class T>
void release(T& v) {
  T().swap(v);
}

/// Gives the pages of freed heap memory back to the system, for a mesh of `points` points.
/// After a step frees its large structures (the CDT is thousands of medium blocks), glibc
/// keeps them resident, and the next step's large arrays, mmapped afresh, would add to
/// them: the peak RSS would be the sum of two steps instead of the larger one. Only for
/// meshes of at least kTrimPoints points: every trimmed page is faulted in again by the
/// next step (≈ 15 µs a page on a virtual machine), which for the pipeline's parts (10^5
/// quads each, two at a time) cost more time than the memory was worth (builtin:key:20000
/// -k 64: the parts' meshing 21 → 29 s on one thread; the Gulf at 10^7 quads: 18 s of
/// system time).
inline constexpr std::int64_t kTrimPoints = std::int64_t{1} << 20;
inline void trim_heap(std::int64_t points, std::int64_t from = kTrimPoints) {
#ifdef __GLIBC__
  if (points >= from) malloc_trim(0);
#else
  (void)points;
  (void)from;
#endif
}

/// |a| as sqrt(x² + y²), and |b − a|: the mesher's lengths. Not core's norm (std::hypot),
/// whose care against overflow (coordinates here are at most ~10^7) was a tenth of the
/// mesher's time.
inline double length(Point a) { return std::sqrt(dot(a, a)); }
inline double length(Point a, Point b) { return length(b - a); }

/// The quads around every vertex (CSR): quads of v are quad[start[v] .. start[v + 1]),
/// in ascending quad order. Quad ids and offsets in 32 bits: four per quad, this is the
/// largest array of the smoothing and clean-up steps, and one mesher call never makes 2^30
/// quads (200 GB at its 200 bytes a quad; the pipeline meshes larger regions part by part).
struct VertexQuads {
  std::vector<std::uint32_t> start;
  std::vector<std::int32_t> quad;
};
inline VertexQuads vertex_quads(const QuadMesh& mesh) {
  if (mesh.n_quads() >= (std::int64_t{1} << 30))
    throw std::length_error("mesher: 2^30 quads or more in one region (mesh it in parts, -k)");
  VertexQuads vq;
  vq.start.assign(mesh.n_vertices() + 1, 0);
  vq.quad.resize(static_cast<std::size_t>(mesh.n_quads()) * 4);
  for (const auto& q : mesh.quads)
    for (auto v : q) ++vq.start[v + 1];
  for (std::int64_t v = 0; v < mesh.n_vertices(); ++v) vq.start[v + 1] += vq.start[v];
  auto fill = vq.start;
  for (std::int64_t q = 0; q < mesh.n_quads(); ++q)
    for (auto v : mesh.quads[q]) vq.quad[fill[v]++] = static_cast<std::int32_t>(q);
  return vq;
}

/// Removes, in place, the vertices v with drop_vertex(v) (no kept quad may use them) and
/// the quads q with drop_quad(q); the others keep their order (so boundary vertices, first
/// and never dropped, keep their ids). Boundary edges follow. Returns each old vertex's new
/// id (-1: dropped).
template <class DropVertex, class DropQuad>
std::vector<std::int64_t> compact_mesh(QuadMesh& mesh, DropVertex&& drop_vertex,
                                       DropQuad&& drop_quad) {
  std::vector<std::int64_t> new_id(mesh.coords.size(), -1);
  std::int64_t n = 0;
  for (std::int64_t v = 0; v < mesh.n_vertices(); ++v) {
    if (drop_vertex(v)) continue;
    new_id[v] = n;
    mesh.coords[n] = mesh.coords[v];
    mesh.vertex_tag[n] = mesh.vertex_tag[v];
    ++n;
  }
  mesh.coords.resize(n);
  mesh.vertex_tag.resize(n);
  std::int64_t m = 0;
  for (std::int64_t q = 0; q < mesh.n_quads(); ++q) {
    if (drop_quad(q)) continue;
    for (auto& v : mesh.quads[q]) v = new_id[v];
    mesh.quads[m] = mesh.quads[q];
    mesh.quad_part[m] = mesh.quad_part[q];
    ++m;
  }
  mesh.quads.resize(m);
  mesh.quad_part.resize(m);
  for (auto& e : mesh.boundary_edges)
    for (auto& v : e) v = new_id[v];
  return new_id;
}

/// The scaled Jacobian of quad q of `mesh` at its current coordinates.
inline double quad_sj(const QuadMesh& mesh, std::int64_t q) {
  const auto& v = mesh.quads[q];
  return scaled_jacobian(mesh.coords[v[0]], mesh.coords[v[1]], mesh.coords[v[2]],
                         mesh.coords[v[3]]);
}

/// The smallest scaled Jacobian of the quads around vertex v (`around`: vertex_quads(mesh)).
inline double vertex_min_sj(const QuadMesh& mesh, const VertexQuads& around, std::int64_t v) {
  double m = INFINITY;
  for (auto i = around.start[v]; i < around.start[v + 1]; ++i)
    m = std::min(m, quad_sj(mesh, around.quad[i]));
  return m;
}

// The boundary index and point_segment_distance are shared with the subregion builder: a
// public header of their own (quadmesh/boundary_index.hpp), named here as before.
using paraquad::BoundaryIndex;
using paraquad::point_segment_distance;

/// Where each region point lies along its ring: its ring, its arc length from the ring's
/// first point, and each ring's perimeter (`next`: segment_boxes' successor of each
/// point), for "how far along the ring" tests.
struct RingArcs {
  RingArcs(const Region& region, const std::vector<std::int64_t>& next);
  /// Distance along ring r between arc positions a and b (the shorter way round).
  double along(std::int64_t r, double a, double b) const {
    const double d = std::abs(a - b);
    return std::min(d, perimeter[r] - d);
  }
  std::vector<std::int64_t> ring_of;
  std::vector<double> arc, perimeter;
};

/// The spacing to resample the boundary at, per region point: h, or less where the region
/// is thinner than h there — the distance to the nearest segment of another ring, or of
/// its own ring much farther along it than across (a fold, a pinch, a narrow inlet) — graded
/// along the ring (growth 0.5 per unit length) so that it changes gently.
std::vector<double> boundary_spacing(const Region& region, const Sizing& sizing);

/// The region with, on every segment, the foot of each vertex that comes much nearer to it
/// than the segment is long (a pinch: a vertex 0.25 m from a 200 m segment) inserted as a
/// new point. The geometry is the same; boundary_spacing then sees the pinch from both sides.
Region with_pinch_points(const Region& region, const Sizing& sizing);

/// Points in a dense uniform grid over a box: "is any point within r of q?" by scanning the
/// few cells around q. The cell grows when the box is large for the points expected, so
/// memory stays proportional to the points.
class PointGrid {
 public:
  PointGrid(const Box& box, double cell, std::int64_t expected_points);
  void insert(Point p);
  bool any_within(Point q, double r) const;

 private:
  std::int64_t cell_of(Point p) const;
  Box box_;
  double cell_;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> head_;  // first point of each cell, -1 for none
  std::vector<std::int32_t> next_;
  std::vector<Point> points_;
};

/// The local target size, graded from the boundary spacing: s(p) = min(h, min_v (l_v +
/// g |p - v|)) over the boundary vertices v whose local spacing l_v (the mean of their two
/// segments) is below h/2, with growth g = 0.5 (rows of spacing s, s 1.5, s 1.5^2 ... toward
/// h). Uniform (h everywhere) when the boundary has no such vertex.
///
/// With a user's size field (Sizing::field, h = its h_max) the local size is also at most
/// that field's value: s(p) = min(the formula above, field(p)), and capped/below read the
/// field before its clip at h_max (SizeFunction::unclipped), so that the margins around
/// graded zones follow it as they follow the boundary's grading.
///
/// The user's field is read scaled by kGradedRefinementScale: the refinement's triangles
/// (circumradius up to 0.75 s, points at least 0.45 s apart) pair into quads whose edges
/// are about 0.75 s (builtin:key graded 2 to 20: median edge / h 0.75 unscaled), so the
/// refinement is asked for a size that long to give quads of the field's size.
inline constexpr double kGradedRefinementScale = 1.33;
class SizeField {
 public:
  SizeField(const Region& boundary, double h);
  SizeField(const Region& boundary, const Sizing& sizing);
  double operator()(Point p) const;
  /// min(cap, min_v (l_v + g |p - v|)): the size field's formula capped at `cap` instead of
  /// h (with cap > h, below cap exactly within (cap - h) / g of where the field is below h).
  double capped(Point p, double cap) const;
  /// Whether capped(p, c) < cap for any c > cap: some fine vertex has l_v + g |p - v| < cap.
  /// Stops at the first such vertex (a query near the boundary need not find the nearest).
  bool below(Point p, double cap) const;
  bool uniform() const { return fine_.empty() && !user_; }
  /// Whether a user's graded field is set (then rows of the front follow it).
  bool user_graded() const { return user_ != nullptr; }
  /// The user's field at p clipped at h (unscaled: the quad edge length wanted there), or h.
  double target(Point p) const { return user_ ? std::min(h_, user_->at(p)) : h_; }
  double h() const { return h_; }

 private:
  /// capped(p, cap), or with `first_below` the first value below cap the scan finds.
  double scan(Point p, double cap, bool first_below) const;

  double h_;
  std::shared_ptr<const SizeFunction> user_;  // the user's graded field, or null
  double growth_ = 0.5;
  double l_min_ = 0;
  Box box_;
  double cell_ = 1;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> start_;             // CSR over cells
  std::vector<std::pair<Point, double>> fine_;  // (vertex, spacing), grouped by cell
  std::vector<float> floor_;                    // per cell: a lower bound of the field there
  std::vector<float> cell_l_min_;               // per cell: a lower bound of its vertices' spacing
};

/// The square lattice of step 2 (quadmesh/lattice_frame.hpp): the region's own
/// (lattice_frame_of), or the one MeshOptions::lattice_frame gives.
using ::paraquad::LatticeFrame;

/// Lattice indices (i, j) of each interior point; kNotLattice for a row or graded point.
using LatticeIndex = std::array<std::int32_t, 2>;
inline constexpr LatticeIndex kNotLattice{INT32_MIN, INT32_MIN};

/// Step 2: interior points (rows of the front, then the lattice core), only where the size
/// field is h; then, where it is finer, graded points (refine_points). With `lattice`
/// non-null, it gets the lattice frame and each returned point's lattice index.
struct LatticeOut {
  LatticeFrame frame;
  std::vector<LatticeIndex> index;
};
/// `graded_rows`: with a user's field, rows follow it into the graded zone (else they stay
/// where the size is h, as without one). `frame`: the lattice to lay (a partition's, shared
/// by its parts; its spacing must be h); null: the region's own lattice_frame_of.
/// `rowless` (a flag per boundary point, or null): no row is offset from a flagged vertex.
/// `phase_from_sides`: the region's own lattice in phase with its straight sides
/// (lattice_frame_of).
std::vector<Point> place_interior_points(const Region& boundary, double h, int rows,
                                         const BoundaryIndex& index, const SizeField& size,
                                         LatticeOut* lattice = nullptr, bool graded_rows = true,
                                         const LatticeFrame* frame = nullptr,
                                         const std::vector<std::uint8_t>* rowless = nullptr,
                                         bool phase_from_sides = true);

/// A box of lattice nodes [i0, i0 + ni) × [j0, j0 + nj), for arrays with an entry per node.
struct LatticeBox {
  std::int64_t i0 = 0, j0 = 0, ni = 0, nj = 0;
  /// The box of the cell keys (lattice_cell_key) that `key_of` gives for each of `items`,
  /// grown by `margin` nodes on every side; empty for no items.
  template <class Items, class KeyOf>
  static LatticeBox of_keys(const Items& items, KeyOf key_of, std::int64_t margin = 0);
  bool contains(std::int64_t i, std::int64_t j) const {
    return i >= i0 && j >= j0 && i < i0 + ni && j < j0 + nj;
  }
  /// The entry of node (i, j), which must be in the box.
  std::size_t slot(std::int64_t i, std::int64_t j) const {
    return static_cast<std::size_t>((i - i0) * nj + (j - j0));
  }
  std::size_t nodes() const { return static_cast<std::size_t>(ni * nj); }
  /// Whether an entry per node is worth it for `members` members: a non-empty box with at
  /// most kDenseCellsPerPoint nodes per member (and 4096 more), a region that fills a
  /// fair part of its box.
  bool dense_for(std::size_t members) const;
};

/// The lattice points of `lattice` by index, sorted (a binary search, 16 bytes a point).
class LatticePoints {
 public:
  explicit LatticePoints(const LatticeOut& lattice);
  /// The interior index of lattice point (i, j), or -1.
  std::int64_t operator()(std::int64_t i, std::int64_t j) const {
    if (!dense_.empty()) return box_.contains(i, j) ? dense_[box_.slot(i, j)] : -1;
    return sparse(i, j);
  }
  /// (cell key of (i, j), interior index) of every lattice point, by key.
  const std::vector<std::pair<std::int64_t, std::int64_t>>& all() const { return at_; }
  /// The lattice points' box.
  const LatticeBox& box() const { return box_; }

 private:
  std::int64_t sparse(std::int64_t i, std::int64_t j) const;
  std::vector<std::pair<std::int64_t, std::int64_t>> at_;
  // The index over the points' box where it is dense (LatticeBox::dense_for: the lookups of
  // the core were binary searches, a tenth of the mesher's time on the Gulf of Mexico at
  // 2 km); else the lookups search at_.
  LatticeBox box_;
  std::vector<std::int32_t> dense_;
};

/// A box of lattice nodes with a byte per node is used where it has at most this many
/// nodes per member (a region that fills a fair part of its box); else sorted keys.
inline constexpr std::int64_t kDenseCellsPerPoint = 8;

inline std::int64_t lattice_cell_key(std::int64_t i, std::int64_t j) {
  return (i << 32) | static_cast<std::uint32_t>(static_cast<std::int32_t>(j));
}
inline std::int64_t lattice_key_i(std::int64_t k) { return k >> 32; }
inline std::int64_t lattice_key_j(std::int64_t k) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(k));
}

template <class Items, class KeyOf>
LatticeBox LatticeBox::of_keys(const Items& items, KeyOf key_of, std::int64_t margin) {
  LatticeBox box;
  if (items.empty()) return box;
  std::int64_t imin = INT64_MAX, imax = INT64_MIN, jmin = INT64_MAX, jmax = INT64_MIN;
  for (const auto& item : items) {
    const std::int64_t k = key_of(item), i = lattice_key_i(k), j = lattice_key_j(k);
    imin = std::min(imin, i), imax = std::max(imax, i);
    jmin = std::min(jmin, j), jmax = std::max(jmax, j);
  }
  box.i0 = imin - margin;
  box.j0 = jmin - margin;
  box.ni = imax + 1 + margin - box.i0;
  box.nj = jmax + 1 + margin - box.j0;
  return box;
}

inline bool LatticeBox::dense_for(std::size_t members) const {
  return ni > 0 && nj > 0 &&
         ni * nj <= kDenseCellsPerPoint * static_cast<std::int64_t>(members) + 4096;
}

/// No point but lattice points within this many h of a core cell's centre: 0.71 would
/// keep every other point out of the cell; 2.75 leaves two lattice cells between the
/// front's rows and the core, so that the fronts from the region boundary and from the
/// core's loops meet among lattice triangles, which pair into the lattice's own squares.
/// With 0.75 the band was one cell wide beside the rows: key:4000 had 120 irregular
/// boundary vertices (21 before the core) and the pipe's worst quad stayed at 0.50.
inline constexpr double kCoreClearance = 2.75;
/// Where the size field is graded, a cell must also lie kCoreGradedMargin h or more from
/// where it falls below h.
inline constexpr double kCoreGradedMargin = 3.0;

/// The lattice's core (step 3b): the lattice cells that the triangulation need not see.
/// A cell (i, j), lower-left corner (i, j), is a candidate when its four corners are
/// lattice points, no boundary segment comes within 0.75 h of its centre (so none meets
/// it), no other interior point within kCoreClearance h, and (graded size field) no size
/// below h within kCoreGradedMargin h. Returns the sorted cell keys (lattice_cell_key).
std::vector<std::int64_t> lattice_core_cells(const std::vector<Point>& interior,
                                             const LatticeOut& lattice,
                                             const LatticePoints& point_at,
                                             const BoundaryIndex& index, const SizeField& size);
/// Removes from `cells` (sorted keys) the cells around every lattice point of the L-shaped
/// path from lattice point a to b (first along i, then along j): a corridor two cells wide
/// that joins the band on both sides.
void cut_lattice_corridor(std::vector<std::int64_t>& cells, LatticeIndex a, LatticeIndex b);

/// The core built from `cells` (sorted keys, each with its four corners in `lattice`):
/// cells that meet another only at a corner are dropped (the larger key first) until the
/// core's boundary is a set of simple loops (`cells` keeps what is left); the core's cells
/// become quads as they are, the triangulation gets the loops as constraints and only the
/// band between them and the region boundary. Indices are into `interior`.
struct LatticeCore {
  std::vector<std::vector<std::int64_t>> loops;  ///< the core's boundary loops
  std::vector<std::int64_t> inside;              ///< points all four of whose cells are core
  /// the core cells, counter-clockwise (32-bit: the core is only built below 2^31 points)
  std::vector<std::array<std::int32_t, 4>> quads;
};
LatticeCore lattice_core(std::vector<std::int64_t>& cells, const std::vector<Point>& interior,
                         const LatticePoints& point_at);

/// Graded points where the size field is below h: Delaunay refinement of the constrained
/// triangulation of the boundary and `points` (circumcentres, else centroids, of triangles
/// whose circumradius exceeds 0.75 s), never on or near a boundary segment and never
/// closer than about s/2 to another point, so that it terminates. Returns the points added.
std::vector<Point> refine_points(const Region& boundary, const std::vector<Point>& points,
                                 const SizeField& size, const BoundaryIndex& index);

/// A triangulation of the domain: boundary points first (region point i is vertex i), then
/// the interior points. nbr[t][i] is the triangle across edge (v[i], v[i+1]) or -1 on the
/// boundary.
struct Triangulation {
  std::vector<Point> xy;
  std::vector<std::array<std::int64_t, 3>> tri;
  std::vector<std::array<std::int64_t, 3>> nbr;
};

/// Step 3: constrained Delaunay triangulation (CGAL) of the boundary and the interior
/// points, keeping the triangles inside the domain (odd nesting depth).
/// `interior` is taken by value: the caller may move it in, so that the points are not held
/// twice while the CDT, the mesher's largest structure, is alive. Freed heap pages go back
/// to the system between its steps for `trim_heap_from` points or more (see trim_heap).
Triangulation triangulate(const Region& boundary, std::vector<Point> interior,
                          std::int64_t trim_heap_from = kTrimPoints);

/// For each connected component of the triangles of `t` with an odd number of them, the
/// vertices in [first, first + count) that it has, ascending; components in the order of
/// their first triangle (band_parity.cpp; each component of an all-quad mesh needs an even
/// number of triangles).
std::vector<std::vector<std::int64_t>> odd_components(const Triangulation& t, std::int64_t first,
                                                      std::int64_t count);

/// The same for the band of step 3b — `prepared`'s rings and the core's `loops` (of
/// `interior` points) as constraints, loop points numbered from prepared.n_points() loop by
/// loop — foreseen from the rings' nesting and Euler's formula, without triangulating it:
/// what odd_components finds in triangulate's band (whose triangles come sorted by vertex
/// ids, so its components come in the order of their smallest vertex). Rings must neither
/// cross nor touch; every band point lies strictly inside the band.
std::vector<std::vector<std::int64_t>> odd_band_components(
    const Region& prepared, const std::vector<std::vector<std::int64_t>>& loops,
    const std::vector<Point>& interior);

/// The neighbour of a cell across one of its edges.
/// 8 bytes (bit-fields), not 16: four per cell, the links are the mixed mesh's largest array.
struct Link {
  std::int64_t cell : 61 = -1;  ///< -1 on the boundary
  std::int64_t edge : 3 = -1;   ///< the shared edge's index in that cell
};

/// A mixed mesh of quads and triangles (v[3] == -1 for a triangle), counter-clockwise;
/// edge k of a cell joins v[k] to v[k+1]; link[c][k] is the cell across it.
struct MixedMesh {
  std::vector<Point> xy;
  std::vector<std::array<std::int64_t, 4>> cells;
  std::vector<std::array<Link, 4>> link;
  std::int64_t n_triangles() const {
    std::int64_t n = 0;
    for (const auto& c : cells) n += c[3] < 0;
    return n;
  }
};

/// Step 4: frontal pairing of triangles into quads (a pair is merged only if the quad's
/// scaled Jacobian is at least `min_sj`). Consumes `t`, freeing each of its arrays as soon
/// as it is done with it.
MixedMesh merge_triangles(Triangulation&& t, double min_sj);

/// Repair of the quads below SJ `below` that moving vertices cannot lift (optimize_quads ran
/// before): a quad whose corners are all on the boundary in a strip one quad wide, a flat
/// boundary vertex that one quad alone covers (a corner of almost 180°), a sharp tip split
/// between two quads. For each such quad, worst first, it tries every rotation of its
/// interior edges (the two other diagonals of the hexagon of the two quads, as rotate_edges),
/// that hexagon as three quads around a new point, and the refinement around each of its
/// free corners (every quad there cut into three through the midpoints of its edges at that
/// corner), relaxes the free vertices of the
/// change by pattern search, and keeps the change that lifts the smallest SJ around it the
/// most; none that lowers it. So the mesh minimum never falls, nothing is inverted, the mesh
/// stays all-quad and conforming and boundary vertices are never added or moved. Returns
/// the changes kept. Deterministic (quads in order of SJ, then index).
std::int64_t repair_quads(QuadMesh& mesh, double below, int sweeps);

/// Step 5: closes the leftover triangles (an even number per connected component) by
/// split paths and templates. On success returns true and fills `quads` (all-quad);
/// `closures` counts the paths used. On failure (a triangle with no partner, or two
/// one-split triangles facing each other across a split edge whose union is not convex)
/// returns false and appends to `trouble` points inside the cells at fault, where the caller
/// refines the triangulation before trying again.
/// With `merge_stuck_pairs`, a facing pair that no path resolves is merged into one quad
/// even though it is not convex (SJ <= 0), and the closure goes on: step 7 (mend_quads)
/// re-meshes the patch around it, at the patch's cost rather than a whole round's.
bool close_triangles(MixedMesh& mesh, std::vector<std::array<std::int64_t, 4>>& quads,
                     std::int64_t& closures, std::vector<Point>& trouble,
                     bool merge_stuck_pairs = false);

/// What one mend_quads call did.
struct MendFigures {
  std::int64_t patches = 0;   ///< patches meshed again
  std::int64_t replaced = 0;  ///< of those, patches whose new quads replaced the old
};

/// Step 7: local re-meshing. The quads within `rings` vertex rings of the `seeds` (quad ids)
/// form patches (grown where their boundary would touch itself; one per edge-connected
/// component; none of more than half the mesh); each patch's boundary, mesh edges, is
/// meshed again by mesh_prepared_region (with MeshOptions::mend_patches off, at `sizing`),
/// and its quads replace the patch's when their smallest SJ is
/// larger than the patch's. Boundary edges and vertices outside the replaced patches keep
/// their order (ids shift past removed inner vertices); the new vertices and quads follow.
/// Patches that fail (an invalid ring, a mesher error) are left as they were. `source`
/// names the region in the patches' messages. Deterministic.
MendFigures mend_quads(QuadMesh& mesh, const std::vector<std::int64_t>& seeds, int rings,
                       const std::string& source, const Sizing& sizing, const MeshOptions& options);

/// Switches of the mesher that only tests set (no user option): they take paths that
/// the options never take, to show what those paths guarantee.
struct MesherTestSwitches {
  bool force_fallback = false;  ///< skip the front and close everything by templates
  /// Triangulate the lattice's core too (step 3b off), as before it.
  bool full_triangulation = false;
  /// Drop the final mesh and make it again from its round's points (the replay that
  /// follows a soft round which did not beat the best mesh), to show the replay is exact.
  bool replay_best_round = false;
};

/// mesh_prepared_region with test switches; mesh_prepared_region is this with none.
QuadMesh mesh_prepared_region_with(const Region& prepared, const Sizing& sizing,
                                   const MeshOptions& options, const MesherTestSwitches& switches,
                                   const Context& ctx, MeshStats& stats);

}  // namespace paraquad::detail
