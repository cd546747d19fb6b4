// paraquad — a tessellation of the region: a planar subdivision into cells (SPEC §1.2–1.3).
//
// Every way of cutting a region into small cells produces this one structure: the clipped
// L_p-CVT (cvt/cvt.hpp, one cell per connected piece of a clipped Voronoi cell), and the
// boundary-conforming triangulations the METIS and MADD baselines partition (one cell per
// triangle or merged group). Partitioners work on its DualGraph (cvt/dual_graph.hpp); the
// partition figures (SPEC §2) and the parts GeoJSON are computed from its edges.
//
// Vertices are shared: two cells that meet along an edge list the same vertex ids, so the
// coordinates of shared vertices are bitwise identical wherever they are written.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"

namespace paraquad {

struct Tessellation {
  /// Every vertex of the subdivision, once.
  std::vector<Point> vertices;
  /// Per vertex: 1 when it lies on the region's boundary (a region vertex, or where a cell
  /// edge meets the boundary), else 0.
  std::vector<std::uint8_t> vertex_on_boundary;

  /// Per cell: the site that generated it (index into `sites`), or -1 when there is none
  /// (triangles). Several cells may share a site: a Voronoi cell that the region's boundary
  /// cuts into pieces gives one cell per piece.
  std::vector<std::int64_t> cell_site;
  /// The sites (CVT generators); empty for triangulations.
  std::vector<Point> sites;
  /// Per cell: its area (> 0).
  std::vector<double> cell_area;

  /// Cell c owns rings cell_ring_start[c] .. cell_ring_start[c+1]) (n_cells + 1 offsets):
  /// its first ring is its outer boundary, counter-clockwise; further rings are holes
  /// (islands of the region inside the cell), clockwise.
  std::vector<std::int64_t> cell_ring_start;
  /// Ring r is ring_vertex[ring_start[r] .. ring_start[r+1]) (n_rings + 1 offsets),
  /// closed implicitly; no two consecutive vertices coincide.
  std::vector<std::int64_t> ring_start;
  std::vector<std::int64_t> ring_vertex;

  /// Every edge of the subdivision, once: its two vertices (v0, v1) and the cells on its
  /// left and right when walking v0 → v1; -1 for outside the region (the edge is then part
  /// of the region's boundary). Every edge of every ring appears here exactly once.
  std::vector<std::array<std::int64_t, 2>> edge_vertices;
  std::vector<std::array<std::int64_t, 2>> edge_cells;

  std::int64_t n_cells() const { return static_cast<std::int64_t>(cell_area.size()); }
  std::int64_t n_edges() const { return static_cast<std::int64_t>(edge_vertices.size()); }
  std::int64_t n_vertices() const { return static_cast<std::int64_t>(vertices.size()); }
  double edge_length(std::int64_t e) const {
    return distance(vertices[edge_vertices[e][0]], vertices[edge_vertices[e][1]]);
  }
};

/// Fills edge_vertices and edge_cells from the cells' rings (each directed ring edge of
/// cell c becomes, or matches, one undirected edge) and checks the subdivision: every edge
/// has at most one cell on each side. Throws InternalError naming the edge otherwise.
/// Edges are numbered in order of first appearance (cell by cell, ring by ring).
void build_tessellation_edges(Tessellation& tessellation);

/// Sum of the cells' areas.
double tessellation_area(const Tessellation& tessellation);

}  // namespace paraquad
