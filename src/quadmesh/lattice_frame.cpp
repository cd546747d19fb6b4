// The lattice frame of a region (quadmesh/lattice_frame.hpp).
#include "quadmesh/lattice_frame.hpp"

#include <cmath>
#include <numbers>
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

namespace {

/// The phase in [0, h) of the lattice along one frame axis that the region's straight,
/// axis-parallel boundary pieces agree on, or the half cell when they do not agree or there
/// are none. `coord` gives a point's coordinate along that axis (from the box's low side).
/// A vertex counts when both its segments run within 0.6° of a frame axis: the rows of the
/// front are offset from it by whole cells, so a lattice at its phase continues them
/// (a square or a plate then meshes as one grid; a lattice half a cell off them leaves a
/// pair of singular vertices at a corner). The phases are averaged on the circle,
/// weighted by the vertices' segment lengths; they agree when the mean's length is at
/// least half the weight and that weight at least a tenth of the boundary's length.
double agreed_phase(const std::vector<double>& coord, const std::vector<double>& weight,
                    double total_length, double h) {
  double c = 0, s = 0, w = 0;
  for (std::size_t i = 0; i < coord.size(); ++i) {
    const double a = 2 * std::numbers::pi * coord[i] / h;
    c += weight[i] * std::cos(a);
    s += weight[i] * std::sin(a);
    w += weight[i];
  }
  if (!(w > 0) || w < 0.1 * total_length || std::hypot(c, s) < 0.5 * w) return 0.5 * h;
  double phase = std::atan2(s, c) / (2 * std::numbers::pi) * h;
  if (phase < 0) phase += h;
  return phase < h ? phase : 0.0;
}

}  // namespace

LatticeFrame lattice_frame_of(const Region& boundary, double h, bool phase_from_sides) {
  const double theta = dominant_direction(boundary);
  LatticeFrame f;
  f.cos = std::cos(theta);
  f.sin = std::sin(theta);
  f.h = h;
  Box box;
  std::vector<Point> uv(boundary.points.size());
  for (std::size_t i = 0; i < uv.size(); ++i) {
    uv[i] = f.to_frame(boundary.points[i]);
    box.add(uv[i]);
  }
  if (box.empty()) return f;
  if (!phase_from_sides) {
    f.u0 = box.xmin + 0.5 * h;
    f.v0 = box.ymin + 0.5 * h;
    return f;
  }
  // The axis-parallel vertices: their coordinates from the box's corner and their weights.
  std::vector<double> us, vs, weights;
  double total_length = 0;
  const double tolerance = 0.01;  // sin 0.57°
  auto parallel = [&](Point d, double l) {
    return l > 0 && std::min(std::abs(d.x), std::abs(d.y)) <= tolerance * l;
  };
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r) {
    const auto s = boundary.ring_start[r], e = boundary.ring_start[r + 1];
    for (auto i = s; i < e; ++i) {
      const Point a = uv[i == s ? e - 1 : i - 1], p = uv[i], b = uv[boundary.next_in_ring(r, i)];
      const double before = std::hypot(p.x - a.x, p.y - a.y);
      const double after = std::hypot(b.x - p.x, b.y - p.y);
      total_length += after;
      if (!parallel(p - a, before) || !parallel(b - p, after)) continue;
      us.push_back(p.x - box.xmin);
      vs.push_back(p.y - box.ymin);
      weights.push_back(0.5 * (before + after));
    }
  }
  f.u0 = box.xmin + agreed_phase(us, weights, total_length, h);
  f.v0 = box.ymin + agreed_phase(vs, weights, total_length, h);
  return f;
}

}  // namespace paraquad
