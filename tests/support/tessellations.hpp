// Test support: hand-made tessellations (cvt/tessellation.hpp) from lists of cell rings.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "tessellation/tessellation.hpp"

namespace paraquad::test {

/// A cell: its outer ring counter-clockwise, then its holes clockwise (not closed).
using CellRings = std::vector<std::vector<Point>>;

/// Signed shoelace area of a ring (relative to its first point, for accuracy).
inline double shoelace_area(const std::vector<Point>& ring) {
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < ring.size(); ++i)
    twice += cross(ring[i] - ring[0], ring[i + 1] - ring[0]);
  return 0.5 * twice;
}

/// A tessellation of the given cells: vertices shared by exact coordinates (numbered in
/// order of first appearance), cell areas by shoelace, edges built. cell_site[c] = c when
/// `sites` has one site per cell, else -1.
inline Tessellation make_tessellation(const std::vector<CellRings>& cells,
                                      std::vector<Point> sites = {}) {
  Tessellation t;
  std::map<std::pair<double, double>, std::int64_t> ids;
  t.cell_ring_start.push_back(0);
  t.ring_start.push_back(0);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    double area = 0.0;
    for (const auto& ring : cells[c]) {
      area += shoelace_area(ring);
      for (const Point p : ring) {
        const auto [it, inserted] = ids.try_emplace({p.x, p.y}, t.n_vertices());
        if (inserted) t.vertices.push_back(p);
        t.ring_vertex.push_back(it->second);
      }
      t.ring_start.push_back(static_cast<std::int64_t>(t.ring_vertex.size()));
    }
    t.cell_ring_start.push_back(static_cast<std::int64_t>(t.ring_start.size()) - 1);
    t.cell_area.push_back(area);
    t.cell_site.push_back(sites.size() == cells.size() ? static_cast<std::int64_t>(c) : -1);
  }
  t.sites = std::move(sites);
  build_tessellation_edges(t);
  return t;
}

/// The cells of an nx × ny grid of squares of side h from `origin`; cell (i, j) is number
/// j·nx + i. Every cell lists the grid vertices on its sides (so all cells are squares of
/// four vertices).
inline std::vector<CellRings> grid_cells(int nx, int ny, double h = 1.0, Point origin = {}) {
  std::vector<CellRings> cells;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x0 = origin.x + i * h, y0 = origin.y + j * h;
      const double x1 = origin.x + (i + 1) * h, y1 = origin.y + (j + 1) * h;
      cells.push_back({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}});
    }
  return cells;
}

inline Tessellation grid_tessellation(int nx, int ny, double h = 1.0, Point origin = {}) {
  return make_tessellation(grid_cells(nx, ny, h, origin));
}

}  // namespace paraquad::test
