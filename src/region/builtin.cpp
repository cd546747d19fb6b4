// paraquad — the built-in shapes: exact curve definitions, uniform sampling, exact areas.
#include "region/builtin.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace paraquad {
namespace {

constexpr std::string_view kPrefix = "builtin:";
constexpr std::int64_t kDefaultSegments = 4000;
constexpr std::int64_t kMinSegments = 100;
constexpr std::int64_t kMaxSegments = 100'000'000;
constexpr std::int64_t kMinRingSegments = 8;
constexpr double kPi = std::numbers::pi;

// One primitive of a closed curve: a straight segment (r == 0) or a circular arc. The end
// points are kept as designed rather than recomputed from angles, so corners are exact.
struct Primitive {
  Point a, b;          // start and end
  Point c{};           // arc centre
  double r = 0.0;      // arc radius; 0 for a straight segment
  double t0 = 0.0;     // arc start angle
  double sweep = 0.0;  // signed arc sweep, > 0 counter-clockwise

  bool is_arc() const { return r > 0.0; }
  double length() const { return is_arc() ? r * std::abs(sweep) : distance(a, b); }
  // Fewest pieces: one per segment, one per started quarter turn of an arc (so a
  // half-disc never degenerates to its chord).
  std::int64_t min_pieces() const {
    if (!is_arc()) return 1;
    return std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::ceil(std::abs(sweep) / (0.5 * kPi) - 1e-9)));
  }
  // Start point of piece k of n (k < n).
  Point piece_start(std::int64_t k, std::int64_t n) const {
    if (k == 0) return a;
    const double s = static_cast<double>(k) / static_cast<double>(n);
    if (!is_arc()) return a + s * (b - a);
    const double t = t0 + s * sweep;
    return {c.x + r * std::cos(t), c.y + r * std::sin(t)};
  }
  Primitive reversed() const {
    Primitive p = *this;
    std::swap(p.a, p.b);
    p.t0 = t0 + sweep;
    p.sweep = -sweep;
    return p;
  }
};

using Curve = std::vector<Primitive>;

struct Shape {
  std::vector<Curve> rings;  // rings[0] outer (CCW), then holes (CW)
};

// Builds a closed curve primitive by primitive from a start point. A definition error
// (an arc whose end is not on its circle, a curve that does not close) is a bug of this
// file, hence InternalError.
class CurveBuilder {
 public:
  explicit CurveBuilder(Point start) : start_(start), at_(start) {}

  CurveBuilder& line_to(Point p) {
    if (p != at_) curve_.push_back({at_, p});
    at_ = p;
    return *this;
  }

  // Arc about `centre` from the current point to `p` (p == current point: full circle).
  CurveBuilder& arc_to(Point p, Point centre, bool ccw) {
    const double r = distance(at_, centre);
    if (!(r > 0.0) || std::abs(distance(p, centre) - r) > 1e-9 * r)
      throw InternalError("builtin: arc end point not on its circle");
    const double t0 = std::atan2(at_.y - centre.y, at_.x - centre.x);
    double sweep = ccw ? 2.0 * kPi : -2.0 * kPi;
    if (p != at_) {
      // The counter-clockwise sweep in (0, 2π); a clockwise arc goes the other way round.
      sweep = std::atan2(p.y - centre.y, p.x - centre.x) - t0;
      while (sweep <= 0.0) sweep += 2.0 * kPi;
      while (sweep >= 2.0 * kPi) sweep -= 2.0 * kPi;
      if (!ccw) sweep -= 2.0 * kPi;
    }
    curve_.push_back({at_, p, centre, r, t0, sweep});
    at_ = p;
    return *this;
  }

  Curve close() {
    line_to(start_);
    if (curve_.empty()) throw InternalError("builtin: empty curve");
    return curve_;
  }

 private:
  Point start_, at_;
  Curve curve_;
};

Curve reversed(const Curve& curve) {
  Curve out;
  out.reserve(curve.size());
  for (auto it = curve.rbegin(); it != curve.rend(); ++it) out.push_back(it->reversed());
  return out;
}

Curve circle_cw(Point centre, double r) {
  const Point s{centre.x + r, centre.y};
  return reversed(CurveBuilder(s).arc_to(s, centre, true).close());
}

// --- builtin:key -------------------------------------------------------------------------

// A notch in the lower edge of the blade, from x0 to x1 (cut upwards into the blade).
struct Notch {
  enum Kind { kV, kRect, kHalfDisc } kind;
  double x0, x1;
  double depth;  // kRect only; a V is right-angled (depth = half width), a half-disc too
};

// A ward: a rectangular cut in the upper edge of the blade, from x0 to x1.
struct Ward {
  double x0, x1, depth;
};

Shape make_key() {
  constexpr double kBowR = 1000.0;     // bow: circle about the origin
  constexpr Point kHole{-350.0, 0.0};  // key-ring hole
  constexpr double kHoleR = 320.0;
  constexpr double kCollarHalf = 480.0;  // collar half height
  constexpr double kBladeX = 1250.0;     // collar → blade step
  constexpr double kTipX = 5300.0;       // blade: kBladeX .. kTipX (4050 long)
  constexpr double kTop = 280.0, kBottom = -300.0;
  constexpr double kTopChamfer = 120.0, kBottomChamfer = 150.0;  // 45° tip chamfers
  constexpr Notch kNotches[] = {
      {Notch::kV, 1500, 1800, 0},        {Notch::kRect, 1950, 2150, 120},
      {Notch::kV, 2250, 2650, 0},        {Notch::kHalfDisc, 2740, 3000, 0},
      {Notch::kRect, 3120, 3380, 180},   {Notch::kV, 3480, 3720, 0},
      {Notch::kHalfDisc, 3850, 4050, 0}, {Notch::kRect, 4220, 4380, 90},
      {Notch::kV, 4480, 4820, 0},
  };
  constexpr Ward kWards[] = {
      {4200, 4450, 60}, {3000, 3500, 80}, {1500, 1700, 100}};  // right to left

  const double xb = std::sqrt(kBowR * kBowR - kCollarHalf * kCollarHalf);  // bow meets collar
  // Outer ring, counter-clockwise from the lower bow/collar corner: lower edge left to
  // right, tip, upper edge right to left, round the bow.
  CurveBuilder k({xb, -kCollarHalf});
  k.line_to({kBladeX, -kCollarHalf}).line_to({kBladeX, kBottom});
  for (const Notch& n : kNotches) {
    const double mid = 0.5 * (n.x0 + n.x1), half = 0.5 * (n.x1 - n.x0);
    k.line_to({n.x0, kBottom});
    switch (n.kind) {
      case Notch::kV:
        k.line_to({mid, kBottom + half});
        break;
      case Notch::kRect:
        k.line_to({n.x0, kBottom + n.depth}).line_to({n.x1, kBottom + n.depth});
        break;
      case Notch::kHalfDisc:  // clockwise: over the top of its centre
        k.arc_to({n.x1, kBottom}, {mid, kBottom}, false);
        break;
    }
    k.line_to({n.x1, kBottom});
  }
  k.line_to({kTipX - kBottomChamfer, kBottom}).line_to({kTipX, kBottom + kBottomChamfer});
  k.line_to({kTipX, kTop - kTopChamfer}).line_to({kTipX - kTopChamfer, kTop});
  for (const Ward& w : kWards)
    k.line_to({w.x1, kTop})
        .line_to({w.x1, kTop - w.depth})
        .line_to({w.x0, kTop - w.depth})
        .line_to({w.x0, kTop});
  k.line_to({kBladeX, kTop}).line_to({kBladeX, kCollarHalf}).line_to({xb, kCollarHalf});
  k.arc_to({xb, -kCollarHalf}, {0.0, 0.0}, true);

  return Shape{{k.close(), circle_cw(kHole, kHoleR)}};
}

// --- builtin:pipe ------------------------------------------------------------------------

// p turned by k quarter turns about the origin; exact in floating point.
Point quarter_turns(Point p, int k) {
  for (int i = 0; i < k; ++i) p = {-p.y, p.x};
  return p;
}

Shape make_pipe() {
  constexpr double kHalf = 2000.0;  // plate half side
  constexpr double kCornerR = 400.0;
  constexpr double kTabHalf = 300.0, kTabHeight = 250.0;  // top and bottom tabs
  constexpr double kKeyHalf = 150.0, kKeyDepth = 150.0;   // left and right keyways
  constexpr double kBoreR = 700.0;
  constexpr double kBoltR = 180.0, kBoltAt = 1300.0;
  constexpr double kSlotHalf = 250.0, kSlotR = 120.0, kSlotAt = 1350.0;

  // Outer ring: side k (0 bottom, 1 right, 2 top, 3 left) is the bottom side, drawn left to
  // right with its feature in the middle and the corner arc after it, turned k quarter
  // turns. Even sides carry a tab (outwards), odd sides a keyway (inwards).
  const double s = kHalf - kCornerR;
  CurveBuilder o({-s, -kHalf});
  for (int side = 0; side < 4; ++side) {
    auto q = [side](double x, double y) { return quarter_turns({x, y}, side); };
    const bool tab = side % 2 == 0;
    const double w = tab ? kTabHalf : kKeyHalf, y = tab ? -kHalf - kTabHeight : -kHalf + kKeyDepth;
    o.line_to(q(-w, -kHalf)).line_to(q(-w, y)).line_to(q(w, y)).line_to(q(w, -kHalf));
    o.line_to(q(s, -kHalf)).arc_to(q(kHalf, -s), q(s, -s), true);
  }

  Shape shape;
  shape.rings.push_back(o.close());
  shape.rings.push_back(circle_cw({0.0, 0.0}, kBoreR));
  for (int k = 0; k < 4; ++k)
    shape.rings.push_back(circle_cw(quarter_turns({kBoltAt, kBoltAt}, k), kBoltR));
  // Slots: a horizontal stadium below the bore, turned to the other three sides.
  for (int k = 0; k < 4; ++k) {
    auto q = [k](double x, double y) { return quarter_turns({x, y}, k); };
    const double yc = -kSlotAt;
    CurveBuilder sl(q(-kSlotHalf, yc - kSlotR));
    sl.line_to(q(kSlotHalf, yc - kSlotR)).arc_to(q(kSlotHalf, yc + kSlotR), q(kSlotHalf, yc), true);
    sl.line_to(q(-kSlotHalf, yc + kSlotR))
        .arc_to(q(-kSlotHalf, yc - kSlotR), q(-kSlotHalf, yc), true);
    shape.rings.push_back(reversed(sl.close()));
  }
  return shape;
}

// --- parsing, sampling, area -------------------------------------------------------------

struct Request {
  Shape (*make)();
  std::int64_t segments;
};

[[noreturn]] void bad_input(std::string_view input, std::string_view why) {
  throw InputError(std::string(input) + ": " + std::string(why) +
                   " (allowed: builtin:key, builtin:pipe, optionally followed by :N, N the "
                   "number of boundary segments, an integer from 100 to 100000000; default "
                   "4000)");
}

Request parse(std::string_view input) {
  if (!is_builtin(input)) bad_input(input, "not a built-in shape");
  std::string_view rest = input.substr(kPrefix.size());
  const auto colon = rest.find(':');
  const std::string_view name = rest.substr(0, colon);
  Request req{nullptr, kDefaultSegments};
  if (name == "key")
    req.make = make_key;
  else if (name == "pipe")
    req.make = make_pipe;
  else
    bad_input(input, "unknown built-in shape '" + std::string(name) + "'");
  if (colon != std::string_view::npos) {
    const std::string_view count = rest.substr(colon + 1);
    std::int64_t n = 0;
    // Digits only: from_chars would otherwise accept a leading '-'.
    const bool digits = !count.empty() && std::all_of(count.begin(), count.end(),
                                                      [](char c) { return c >= '0' && c <= '9'; });
    const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
    if (!digits || ec != std::errc() || end != count.data() + count.size() || n < kMinSegments ||
        n > kMaxSegments)
      bad_input(input, "bad segment count '" + std::string(count) + "'");
    req.segments = n;
  }
  return req;
}

// Webster (Sainte-Laguë) apportionment of `total` among items of the given weights, each
// getting at least mins[i]: counts[i] = round(weights[i] / d) for one divisor d (ties and
// minimums aside), so every item's share weight / count is within a factor
// 1 ± 1 / (2 count) of d. Starts from d = Σw / total and moves seat by seat by priority,
// which keeps the result a Webster apportionment; deterministic (ties go to the lower
// index).
std::vector<std::int64_t> apportion(const std::vector<double>& weights,
                                    const std::vector<std::int64_t>& mins, std::int64_t total) {
  const std::size_t n = weights.size();
  double sum_w = 0.0;
  std::int64_t sum_min = 0;
  for (std::size_t i = 0; i < n; ++i) sum_w += weights[i], sum_min += mins[i];
  if (sum_min > total) throw InternalError("builtin: too few segments for the shape's primitives");
  const double d = sum_w / static_cast<double>(total);
  std::vector<std::int64_t> count(n);
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i)
    sum += count[i] = std::max(mins[i], static_cast<std::int64_t>(std::llround(weights[i] / d)));
  while (sum < total) {  // give a piece to the item whose pieces are longest after it
    std::size_t best = 0;
    double best_p = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double p = weights[i] / (static_cast<double>(count[i]) + 0.5);
      if (p > best_p) best_p = p, best = i;
    }
    ++count[best], ++sum;
  }
  while (sum > total) {  // take one from the item whose pieces are shortest after it
    std::size_t best = n;
    double best_p = INFINITY;
    for (std::size_t i = 0; i < n; ++i) {
      if (count[i] <= mins[i]) continue;
      const double p = weights[i] / (static_cast<double>(count[i]) - 0.5);
      if (p < best_p) best_p = p, best = i;
    }
    --count[best], --sum;
  }
  return count;
}

Region sample(const Shape& shape, std::string_view input, std::int64_t total) {
  std::vector<double> ring_len;
  std::vector<std::int64_t> ring_min;
  for (const Curve& c : shape.rings) {
    double len = 0.0;
    std::int64_t mins = 0;
    for (const Primitive& p : c) len += p.length(), mins += p.min_pieces();
    ring_len.push_back(len);
    ring_min.push_back(std::max(kMinRingSegments, mins));
  }
  const auto ring_n = apportion(ring_len, ring_min, total);

  Region region;
  region.source = std::string(input);
  region.crs = "";
  region.points.reserve(static_cast<std::size_t>(total));
  region.segment_tag.reserve(static_cast<std::size_t>(total));
  region.vertex_source.reserve(static_cast<std::size_t>(total));
  for (std::size_t r = 0; r < shape.rings.size(); ++r) {
    const Curve& c = shape.rings[r];
    std::vector<double> len;
    std::vector<std::int64_t> mins;
    for (const Primitive& p : c) len.push_back(p.length()), mins.push_back(p.min_pieces());
    const auto n = apportion(len, mins, ring_n[r]);
    region.begin_ring(r > 0, RingSource{-1, 0, static_cast<std::int32_t>(r)});
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::int64_t k = 0; k < n[i]; ++k) region.add_point(c[i].piece_start(k, n[i]));
    region.end_ring();
  }
  return region;
}

// Signed area of a closed curve: for each primitive the triangle (o, a, b), plus for an
// arc the circular segment between its chord and the arc, ½ r² (θ − sin θ) with the
// signed sweep θ. Relative to the first point o, as ring_signed_area does.
double curve_area(const Curve& curve) {
  const Point o = curve.front().a;
  double area = 0.0;
  for (const Primitive& p : curve) {
    area += 0.5 * cross(p.a - o, p.b - o);
    if (p.is_arc()) area += 0.5 * p.r * p.r * (p.sweep - std::sin(p.sweep));
  }
  return area;
}

}  // namespace

bool is_builtin(std::string_view input) { return input.starts_with(kPrefix); }

Region make_builtin(std::string_view input) {
  const Request req = parse(input);
  return sample(req.make(), input, req.segments);
}

double builtin_exact_area(std::string_view input) {
  const Shape shape = parse(input).make();
  double area = 0.0;
  for (const Curve& c : shape.rings) area += curve_area(c);
  return area;
}

}  // namespace paraquad
