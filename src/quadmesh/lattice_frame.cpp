// The lattice frame of a region (quadmesh/lattice_frame.hpp).
#include "quadmesh/lattice_frame.hpp"

#include <cmath>
#include <vector>

namespace paraquad {

double dominant_direction(const Region& boundary) {
  double c = 0, s = 0;
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
    for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i) {
      const Point d = boundary.points[boundary.next_in_ring(r, i)] - boundary.points[i];
      const double phi = std::atan2(d.y, d.x), l = std::sqrt(dot(d, d));
      c += l * std::cos(4 * phi);
      s += l * std::sin(4 * phi);
    }
  return 0.25 * std::atan2(s, c);
}

LatticeFrame lattice_frame_of(const Region& boundary, double h) {
  const double theta = dominant_direction(boundary);
  LatticeFrame f;
  f.cos = std::cos(theta);
  f.sin = std::sin(theta);
  f.h = h;
  Box box;
  for (const Point& p : boundary.points) box.add(f.to_frame(p));
  if (box.empty()) return f;
  f.u0 = box.xmin + 0.5 * h;
  f.v0 = box.ymin + 0.5 * h;
  return f;
}

}  // namespace paraquad
