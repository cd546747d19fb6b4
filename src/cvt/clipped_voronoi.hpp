// paraquad — Voronoi cells of sites clipped exactly to a region (details of cvt/; tests
// include it to check the energy and its gradient).
//
// Why this shape: the L_p-CVT energy and its gradient need, for every clipped cell, its
// boundary loops and, for every loop vertex, what moves it (SPEC §1.2, §7.1):
//   - a Voronoi vertex moves with the three sites of its Delaunay triangle,
//   - a crossing of a bisector (i, j) with a boundary segment moves with sites i and j,
//   - a vertex of the region's boundary never moves.
// Only cells that the boundary crosses are clipped, against just the boundary segments an
// R-tree finds near them (Cyrus–Beck on the cell's bisector half-planes, evaluated from the
// sites themselves so that the two cells of a bisector agree bitwise on every crossing).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/context.hpp"
#include "core/geometry.hpp"
#include "region/region.hpp"

namespace paraquad::cvt_detail {

/// What a loop vertex is, and hence what moves it. Keys are canonical: the two cells that
/// meet at a vertex give it the same key.
struct VertexKey {
  enum Kind : std::uint8_t { region_vertex = 0, crossing = 1, voronoi = 2 };
  Kind kind = region_vertex;
  std::int64_t a = 0;  ///< region point | boundary segment | Delaunay face
  std::int64_t b = 0;  ///< crossing: the smaller site of the bisector
  std::int64_t c = 0;  ///< crossing: the larger site
  friend bool operator==(const VertexKey&, const VertexKey&) = default;
  friend auto operator<=>(const VertexKey&, const VertexKey&) = default;
};

/// The Voronoi diagram of the sites (plus a far frame of fixed sites that bounds every
/// real cell): Delaunay triangles' circumcentres and, per site, its cell counter-clockwise.
struct VoronoiDiagram {
  std::int64_t n_sites = 0;                             ///< real sites: 0 .. n_sites-1
  std::vector<Point> all_sites;                         ///< real sites, then the frame
  std::vector<Point> face_center;                       ///< circumcentre of each Delaunay face
  std::vector<std::array<std::int64_t, 3>> face_sites;  ///< its three sites
  /// Cell of site i: faces cell_face[cell_start[i] .. cell_start[i+1]) counter-clockwise;
  /// cell_neighbor[k] is the site across the cell edge from face k to face k+1. A site that
  /// coincides with an earlier one has an empty cell.
  std::vector<std::int64_t> cell_start;
  std::vector<std::int64_t> cell_face;
  std::vector<std::int64_t> cell_neighbor;
};

/// Delaunay triangulation (CGAL) of the sites and its dual. Numbering and cells are filled
/// by oneTBB loops: call it inside the caller's task arena (the thread count).
VoronoiDiagram voronoi_diagram(const std::vector<Point>& sites, const Box& region_box);

/// The region's boundary, indexed for clipping and point location. Built once per region;
/// read-only (and so shareable between threads) afterwards.
class RegionClipper {
 public:
  explicit RegionClipper(const Region& region);
  ~RegionClipper();
  RegionClipper(const RegionClipper&) = delete;
  RegionClipper& operator=(const RegionClipper&) = delete;

  const Region& region() const { return region_; }
  const Box& bounds() const { return bounds_; }
  /// Ids of the segments that meet `box`, in no particular order.
  void segments_near(const Box& box, std::vector<std::int64_t>& out) const;
  /// True when p lies inside the region (decided at the nearest boundary segment).
  bool inside(Point p) const;
  /// The ring of a segment (== of its first point).
  std::int64_t ring_of(std::int64_t segment) const { return segment_ring_[segment]; }

 private:
  void build_location_grid();
  /// inside() by the nearest segment's side (the grid's fallback).
  bool nearest_segment_inside(Point p) const;
  struct Index;
  const Region& region_;
  Box bounds_;
  std::vector<std::int64_t> segment_ring_;
  std::unique_ptr<Index> index_;
};

/// One vertex of a clipped cell's boundary loop.
struct LoopVertex {
  Point p;
  VertexKey key;
};

/// A clipped cell: its boundary loops (outer ones counter-clockwise, holes clockwise; the
/// region lies to the left of every loop), as vertex lists closed implicitly.
struct ClippedCell {
  std::vector<std::int64_t> loop_start{0};  ///< n_loops + 1 offsets into vertices
  std::vector<LoopVertex> vertices;
  std::int64_t n_loops() const { return static_cast<std::int64_t>(loop_start.size()) - 1; }
};

/// Clips the Voronoi cell of site i to the region. Throws InternalError when the boundary
/// crossings of the cell cannot be paired (a degenerate touching the tie rules cannot
/// resolve), naming the site.
ClippedCell clip_cell(const RegionClipper& clipper, const VoronoiDiagram& diagram, std::int64_t i);

/// The L_p energy of one clipped cell, ∫ ‖y − x_i‖_p^p dy (p even), with its gradient with
/// respect to every site it depends on, appended as (site, ∂F/∂x, ∂F/∂y) to `gradient`
/// (frame sites omitted) when `gradient` is not null. Also returns the cell's area and
/// first moments through `area` and `moment` (for Lloyd steps), when not null.
double cell_lp_energy(const VoronoiDiagram& diagram, const RegionClipper& clipper, std::int64_t i,
                      const ClippedCell& cell, int p,
                      std::vector<std::pair<std::int64_t, Point>>* gradient, double* area,
                      Point* moment);

/// The whole energy F(X) = Σ_i ∫_{Ω_i ∩ Ω} ‖y − x_i‖_p^p dy and, if `gradient` is not
/// null, ∇F (one Point per site). Cells are processed in parallel (ctx.threads) and
/// reduced in site order, so the result does not depend on the thread count. Per-site
/// areas and centroids are returned when the pointers are not null (area 0: empty cell).
double lp_cvt_energy(const RegionClipper& clipper, const std::vector<Point>& sites, int p,
                     const Context& ctx, std::vector<Point>* gradient,
                     std::vector<double>* areas = nullptr, std::vector<Point>* centroids = nullptr);

}  // namespace paraquad::cvt_detail
