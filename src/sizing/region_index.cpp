// The size field's indexes of the region (sizing/size_field_detail.hpp): exact distances
// to the boundary, point-in-region by banded crossing parity, and the parallel loops every
// pass uses.
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "sizing/size_field_detail.hpp"

namespace paraquad::sizing_detail {

double distance_to_segment(Point q, Point a, Point b) {
  const Point d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
  const Point e = q - (a + t * d);
  return std::sqrt(dot(e, e));  // not hypot: 3x faster, and no overflow at these scales
}

SegmentIndex::SegmentIndex(const Region& region) {
  std::vector<Value> values;
  values.reserve(region.points.size());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
      values.emplace_back(BSegment(BPoint(a.x, a.y), BPoint(b.x, b.y)), i);
    }
  tree_ = decltype(tree_)(values.begin(), values.end());
}

double SegmentIndex::distance(Point p) const {
  double best = INFINITY;
  // The nearest by Boost's own (comparable) measure, then its distance by ours.
  for (auto it = tree_.qbegin(bgi::nearest(BPoint(p.x, p.y), 1)); it != tree_.qend(); ++it) {
    const BSegment& s = it->first;
    best = std::min(best, distance_to_segment(p, {bg::get<0, 0>(s), bg::get<0, 1>(s)},
                                                 {bg::get<1, 0>(s), bg::get<1, 1>(s)}));
  }
  return best;
}

RegionLocator::RegionLocator(const Region& region) {
  Box box;
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
      if (a.y == b.y) continue;  // never crossed (half-open in y)
      a_.push_back(a);
      b_.push_back(b);
      box.add(a);
      box.add(b);
    }
  const auto n = static_cast<std::int64_t>(a_.size());
  band_start_.assign(2, 0);
  if (n == 0) return;
  n_bands_ = std::clamp<std::int64_t>(n / 2, 1, 1 << 16);
  y0_ = box.ymin;
  band_h_ = std::max(box.height(), 1e-300) / static_cast<double>(n_bands_);
  std::vector<std::int64_t> count(n_bands_ + 1, 0);
  for (std::int64_t s = 0; s < n; ++s) {
    const auto lo = band_of(std::min(a_[s].y, b_[s].y)), hi = band_of(std::max(a_[s].y, b_[s].y));
    for (auto k = lo; k <= hi; ++k) ++count[k + 1];
  }
  for (std::int64_t k = 0; k < n_bands_; ++k) count[k + 1] += count[k];
  band_start_ = count;
  band_segments_.resize(count[n_bands_]);
  for (std::int64_t s = 0; s < n; ++s) {
    const auto lo = band_of(std::min(a_[s].y, b_[s].y)), hi = band_of(std::max(a_[s].y, b_[s].y));
    for (auto k = lo; k <= hi; ++k) band_segments_[count[k]++] = s;
  }
}

std::int64_t RegionLocator::band_of(double y) const {
  const double t = std::floor((y - y0_) / band_h_);
  return static_cast<std::int64_t>(std::clamp(t, 0.0, static_cast<double>(n_bands_ - 1)));
}

void RegionLocator::crossings(double y, std::vector<double>& xs) const {
  xs.clear();
  if (band_segments_.empty()) return;
  const auto k = band_of(y);
  for (auto m = band_start_[k]; m < band_start_[k + 1]; ++m) {
    const auto s = band_segments_[m];
    const Point a = a_[s], b = b_[s];
    if ((a.y <= y) != (b.y <= y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
  }
  std::sort(xs.begin(), xs.end());
}

bool RegionLocator::inside(Point p) const {
  if (band_segments_.empty()) return false;
  const auto k = band_of(p.y);
  bool in = false;
  for (auto m = band_start_[k]; m < band_start_[k + 1]; ++m) {
    const auto s = band_segments_[m];
    const Point a = a_[s], b = b_[s];
    if ((a.y <= p.y) != (b.y <= p.y) && a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) > p.x)
      in = !in;
  }
  return in;
}

void parallel_rows(int threads, std::int64_t n, const std::function<void(std::int64_t)>& body) {
  const int t = std::clamp(threads, 1, tbb::info::default_concurrency());
  if (t == 1 || n < 2) {
    for (std::int64_t j = 0; j < n; ++j) body(j);
    return;
  }
  tbb::task_arena arena(t);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n), [&](const auto& range) {
      for (auto j = range.begin(); j < range.end(); ++j) body(j);
    });
  });
}

void both(int threads, const std::function<void()>& a, const std::function<void()>& b) {
  if (std::clamp(threads, 1, tbb::info::default_concurrency()) == 1) {
    a();
    b();
    return;
  }
  tbb::task_arena arena(2);
  arena.execute([&] { tbb::parallel_invoke(a, b); });
}

}  // namespace paraquad::sizing_detail
