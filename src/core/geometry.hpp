// paraquad — basic geometric types shared by every stage.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace paraquad {

/// A point (or vector) of the plane, in metric coordinates.
struct Point {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Point&, const Point&) = default;
};

inline Point operator-(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
inline Point operator+(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }
inline Point operator*(double s, Point a) { return {s * a.x, s * a.y}; }
inline double dot(Point a, Point b) { return a.x * b.x + a.y * b.y; }
/// z-component of the cross product a × b (twice the signed area of (0, a, b)).
inline double cross(Point a, Point b) { return a.x * b.y - a.y * b.x; }
inline double norm(Point a) { return std::hypot(a.x, a.y); }
inline double distance(Point a, Point b) { return norm(b - a); }

/// Distance from q to the segment [a, b] (a point when a == b).
/// The squared distance from q to segment ab (no square root: for comparisons and minima
/// over many segments, whose one root is taken at the end).
inline double point_segment_distance2(Point q, Point a, Point b) {
  const Point d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
  const Point e = q - (a + t * d);
  return dot(e, e);
}

inline double point_segment_distance(Point q, Point a, Point b) {
  const Point d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
  return distance(q, a + t * d);
}

/// Axis-aligned bounding box; empty when lo > hi.
struct Box {
  double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
  void add(Point p) {
    xmin = std::fmin(xmin, p.x);
    ymin = std::fmin(ymin, p.y);
    xmax = std::fmax(xmax, p.x);
    ymax = std::fmax(ymax, p.y);
  }
  bool empty() const { return xmin > xmax || ymin > ymax; }
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
};

/// The smallest distance tolerance that means anything for points placed by arithmetic
/// within `box`: 4 ulps of its largest coordinate (2^-50 of it). A point computed on a
/// segment lies within about an ulp of it, never exactly on it in general; a tolerance
/// relative to the box's size alone falls below that for a small region far from the origin
/// (fuzz_geometry: 3.7e-9 off a 2-unit region at 2^24, whose 10^-9 of the diagonal is 2.8e-9).
inline double rounding_tolerance(const Box& box) {
  return 0x1p-50 *
         std::max({std::abs(box.xmin), std::abs(box.xmax), std::abs(box.ymin), std::abs(box.ymax)});
}

/// Within this of a boundary whose bounding box is `box`, a point is on it: `relative` of
/// the box's diagonal (SPEC §2: 10^-9 for fidelity to the input, 10^-7 for the validity
/// check against a region), at least rounding_tolerance(box).
inline double on_boundary_tolerance(const Box& box, double relative = 1e-9) {
  return std::max(relative * std::hypot(box.width(), box.height()), rounding_tolerance(box));
}

}  // namespace paraquad
