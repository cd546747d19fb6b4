// paraquad — the sizing of a mesh (SPEC §1.6): the target quad edge length every stage
// after boundary preparation reads. It is settled once, by prepare_boundary (or, for a
// partition on its own, by settle_sizing) and handed down; no stage works it out again.
// Uniform (one h) unless a size field is given (src/sizing/size_field.hpp builds one).
#pragma once

#include <cstddef>
#include <memory>

#include "core/geometry.hpp"
#include "region/region.hpp"

namespace paraquad {

/// A size function h(p) > 0 over the plane: the target quad edge length at p. The region
/// stage knows only this interface; src/sizing builds the graded fields. Implementations
/// are immutable once built and safe to call from many threads at once.
class SizeFunction {
 public:
  virtual ~SizeFunction() = default;
  /// h at p, in [h_min(), h_max()].
  virtual double at(Point p) const = 0;
  /// h at p before the clip at h_max(): still at least h_min() and Lipschitz with constant
  /// grade() (so the set where it is below c > h_max lies within (c - h_max) / grade of the
  /// set where at(p) < h_max); the mesher sizes its margins around graded zones by it.
  virtual double unclipped(Point p) const = 0;
  virtual double h_min() const = 0;
  virtual double h_max() const = 0;
  /// The bound on |∇h| the field was limited to.
  virtual double grade() const = 0;
};

struct Sizing {
  /// Uniform: the target edge length. Graded: the largest size, h_max (the mesher's lattice
  /// and front rows are placed at it where the field reaches it).
  double h = 0.0;
  /// The graded field, or null for a uniform h (then every stage behaves exactly as before
  /// size fields existed: the same bytes).
  std::shared_ptr<const SizeFunction> field;

  bool uniform() const { return field == nullptr; }
  /// h at p: field->at(p), or h.
  double at(Point p) const { return field ? field->at(p) : h; }
};

/// ∫ h⁻² dA over the polygon `ring` (closed implicitly), signed like its area (positive
/// when counter-clockwise): the quads it needs at `sizing`. Uniform: area / h². Graded: a
/// triangle fan from its first point, each triangle cut in four while the size at its
/// corners varies by more than 20 % and it holds more than one quad (12 levels at most),
/// the corner rule on the pieces. For small polygons (partition cells); a whole region's
/// estimate is sizing/size_field.hpp's estimated_quads (scanlines on a grid).
double estimated_quads_in_ring(const Point* ring, std::size_t n, const Sizing& sizing);

/// The default rule, the one place it is written: `requested` when it is > 0, else the
/// mean boundary segment length of `region`. Throws InputError when neither is a positive
/// finite length (an empty region).
Sizing settle_sizing(const Region& region, double requested);

}  // namespace paraquad
