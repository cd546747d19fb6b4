// paraquad — the square lattice of the quad mesher's core (mesher step 2), as a value: one
// frame for a whole region, so that the parts of a partition can lay the same lattice as
// the sequential mesh and their separators can run along its lines (issue 25).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/geometry.hpp"
#include "region/region.hpp"

namespace paraquad {

/// Lattice node (i, j) is at u = u0 + i·h, v = v0 + j·h in the frame turned by the angle
/// whose cosine and sine are `cos` and `sin` (x = cos·u − sin·v, y = sin·u + cos·v).
struct LatticeFrame {
  double cos = 1, sin = 0, u0 = 0, v0 = 0, h = 0;
  /// p in frame coordinates (u, v).
  Point to_frame(Point p) const { return {cos * p.x + sin * p.y, -sin * p.x + cos * p.y}; }
  /// Frame coordinates back to the plane.
  Point from_frame(Point u) const { return {cos * u.x - sin * u.y, sin * u.x + cos * u.y}; }
  /// Node (i, j); the mesher and the separators compute it with these same operations, so
  /// that both hold bitwise the same point.
  Point node(std::int64_t i, std::int64_t j) const {
    return from_frame({u0 + static_cast<double>(i) * h, v0 + static_cast<double>(j) * h});
  }
  /// The node nearest to p (rounded in frame coordinates): its indices in i and j.
  void nearest(Point p, std::int64_t& i, std::int64_t& j) const {
    const Point u = to_frame(p);
    i = static_cast<std::int64_t>(std::llround((u.x - u0) / h));
    j = static_cast<std::int64_t>(std::llround((u.y - v0) / h));
  }
  /// True when p is bitwise node (i, j) for the (i, j) nearest to it (set).
  bool is_node(Point p, std::int64_t& i, std::int64_t& j) const {
    if (!(h > 0)) return false;
    nearest(p, i, j);
    const Point q = node(i, j);
    return q.x == p.x && q.y == p.y;
  }
};

/// The dominant boundary direction of `boundary` modulo 90°, weighted by segment length (in
/// radians, in (−π/4, π/4]): the lattice is laid along it so that straight boundaries meet it
/// square.
double dominant_direction(const Region& boundary);

/// The lattice frame the mesher lays in `boundary` (a prepared region) at spacing h: turned
/// by dominant_direction; along each axis in phase with the boundary's straight sides
/// parallel to the frame where those agree (their vertices, weighted by length: a square or
/// a plate meshes as one grid), otherwise its first node half a cell inside the corner of
/// the boundary's box in that frame (always, when `phase_from_sides` is false). An empty
/// region gives the unturned frame at the origin.
LatticeFrame lattice_frame_of(const Region& boundary, double h, bool phase_from_sides = true);

}  // namespace paraquad
