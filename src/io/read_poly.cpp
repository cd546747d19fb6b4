// Triangle .poly reader. The format (Shewchuk's Triangle): a vertex section
// "<n> <dim> <n_attr> <n_markers>" then n lines "<id> <x> <y> [attr...] [marker]"; a segment
// section "<m> <n_markers>" then m lines "<id> <a> <b> [marker]"; a hole section "<h>" then
// h lines "<id> <x> <y>"; optionally a regional-attribute section "<r>" then r lines
// "<id> <x> <y> <attribute> [<max area>]" (read and ignored). '#' starts a comment. Vertex ids
// start at 0 or 1. Every count is checked against the bytes left in the file before anything
// is sized by it: a corrupt header fails with its line named instead of allocating terabytes.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <string_view>
#include <unordered_map>

#include "core/error.hpp"
#include "io/read_text_file.hpp"
#include "io/region_io.hpp"

namespace paraquad {

namespace {

/// Splits the file into non-empty, comment-free lines of whitespace-separated tokens.
class PolyTokens {
 public:
  PolyTokens(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {}

  /// Advances to the next line that has tokens; false at the end of the file.
  bool next_line() {
    tokens_.clear();
    while (tokens_.empty() && pos_ < text_.size()) {
      const auto end = text_.find('\n', pos_);
      std::string_view line(text_.data() + pos_,
                            (end == std::string::npos ? text_.size() : end) - pos_);
      pos_ = end == std::string::npos ? text_.size() : end + 1;
      ++line_no_;
      if (const auto hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        std::size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
        if (j > i) tokens_.push_back(line.substr(i, j - i));
        i = j;
      }
    }
    return !tokens_.empty();
  }

  void require_line(std::string_view what) {
    if (!next_line())
      throw InputError(
          fmt::format("{}: line {}: unexpected end of file, expected {}", file_, line_no_, what));
  }
  std::size_t size() const { return tokens_.size(); }
  long line() const { return line_no_; }
  /// Bytes of the file after the current line.
  std::size_t bytes_left() const { return text_.size() - pos_; }

  /// `n` read from the current line as the number of records of `what` that follow, each a
  /// line of at least `tokens` tokens (so at least 2 bytes per token: a digit and a space or
  /// newline). Fails naming the line when the rest of the file cannot hold that many, so
  /// that no allocation is ever sized by a corrupt count.
  std::int64_t records(std::int64_t n, std::int64_t tokens, std::string_view what) const {
    if (n < 0) fail(fmt::format("negative {} count {}", what, n));
    const auto min_bytes = static_cast<std::uint64_t>(2 * std::max<std::int64_t>(tokens, 1));
    if (static_cast<std::uint64_t>(n) > bytes_left() / min_bytes)
      fail(fmt::format(
          "{} count {} is larger than the file allows ({} bytes follow; each {} line takes at "
          "least {})",
          what, n, bytes_left(), what, min_bytes));
    return n;
  }

  template <class T>
  T get(std::size_t i, std::string_view what) const {
    if (i >= tokens_.size())
      throw InputError(fmt::format("{}: line {}: missing {}", file_, line_no_, what));
    T value{};
    const auto tok = tokens_[i];
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), value);
    if (ec != std::errc() || ptr != tok.data() + tok.size())
      throw InputError(
          fmt::format("{}: line {}: '{}' is not a valid {}", file_, line_no_, tok, what));
    return value;
  }

  [[noreturn]] void fail(std::string_view what) const {
    throw InputError(fmt::format("{}: line {}: {}", file_, line_no_, what));
  }

 private:
  std::string text_;
  std::string file_;
  std::size_t pos_ = 0;
  long line_no_ = 0;
  std::vector<std::string_view> tokens_;
};

struct PolySegment {
  std::int64_t a, b;
  std::int32_t marker;
  long line;
};

}  // namespace

Region read_poly(const std::filesystem::path& path, const Context& ctx) {
  const std::string file = path.string();
  PolyTokens in(read_text_file(file), file);

  in.require_line("the vertex count line");
  const auto n_vertices = in.get<std::int64_t>(0, "vertex count");
  if (n_vertices <= 0)
    in.fail("the vertices must be in the .poly file itself (a separate .node file is not read)");
  const int dim = in.size() > 1 ? in.get<int>(1, "dimension") : 2;
  if (dim != 2) in.fail(fmt::format("dimension {} is not supported (only 2)", dim));
  const auto n_attr = in.size() > 2 ? in.get<std::int64_t>(2, "attribute count") : 0;
  const auto n_vmark = in.size() > 3 ? in.get<std::int64_t>(3, "marker count") : 0;
  if (n_vmark != 0 && n_vmark != 1)
    in.fail(fmt::format("vertex marker count {} must be 0 or 1", n_vmark));
  // Attributes are bounded only by the file: every vertex line holds them all, so a count
  // larger than the bytes left is refused before the token count 3 + attributes + markers
  // (64-bit here) is formed or used.
  if (n_attr < 0) in.fail(fmt::format("negative attribute count {}", n_attr));
  if (static_cast<std::uint64_t>(n_attr) > in.bytes_left() / 2)
    in.fail(fmt::format("attribute count {} is larger than the file allows ({} bytes follow)",
                        n_attr, in.bytes_left()));
  const std::int64_t vertex_tokens = 3 + n_attr + n_vmark;
  in.records(n_vertices, vertex_tokens, "vertex");

  std::vector<Point> xy(n_vertices);
  std::vector<std::int64_t> file_id(n_vertices);
  std::int64_t first_id = 0;
  for (std::int64_t v = 0; v < n_vertices; ++v) {
    in.require_line("a vertex line");
    const auto id = in.get<std::int64_t>(0, "vertex number");
    if (v == 0) {
      if (id != 0 && id != 1) in.fail("vertex numbers must start at 0 or 1");
      first_id = id;
    }
    if (id != first_id + v)
      in.fail(fmt::format("vertex number {} out of order (expected {})", id, first_id + v));
    xy[v] = {in.get<double>(1, "x coordinate"), in.get<double>(2, "y coordinate")};
    if (in.size() < static_cast<std::size_t>(vertex_tokens))
      in.fail("too few values on the vertex line");
    file_id[v] = id;
  }

  in.require_line("the segment count line");
  const auto n_segments = in.get<std::int64_t>(0, "segment count");
  const auto n_smark = in.size() > 1 ? in.get<std::int64_t>(1, "marker count") : 0;
  if (n_smark != 0 && n_smark != 1)
    in.fail(fmt::format("segment marker count {} must be 0 or 1", n_smark));
  if (n_segments < 3) in.fail("a region needs at least 3 segments");
  in.records(n_segments, 3 + n_smark, "segment");
  std::vector<PolySegment> segments(n_segments);
  std::vector<std::int32_t> degree(n_vertices, 0);
  for (std::int64_t s = 0; s < n_segments; ++s) {
    in.require_line("a segment line");
    auto a = in.get<std::int64_t>(1, "segment endpoint") - first_id;
    auto b = in.get<std::int64_t>(2, "segment endpoint") - first_id;
    if (a < 0 || a >= n_vertices || b < 0 || b >= n_vertices)
      in.fail("segment endpoint is not a vertex number of the file");
    if (a == b) in.fail(fmt::format("segment joins vertex {} to itself", a + first_id));
    const std::int32_t marker = n_smark > 0 ? in.get<std::int32_t>(3, "segment marker") : 1;
    segments[s] = {a, b, marker, in.line()};
    ++degree[a];
    ++degree[b];
  }
  for (std::int64_t s = 0; s < n_segments; ++s)
    for (auto v : {segments[s].a, segments[s].b})
      if (degree[v] != 2)
        throw InputError(fmt::format(
            "{}: line {}: vertex {} ({}, {}) is an endpoint of {} segments; the segments must "
            "form closed rings (2 at every vertex)",
            file, segments[s].line, v + first_id, xy[v].x, xy[v].y, degree[v]));

  // Two segments per vertex: walk each ring from its lowest-numbered segment, in that
  // segment's direction.
  std::vector<std::int64_t> first_seg(n_vertices, -1), second_seg(n_vertices, -1);
  for (std::int64_t s = 0; s < n_segments; ++s)
    for (auto v : {segments[s].a, segments[s].b})
      (first_seg[v] < 0 ? first_seg[v] : second_seg[v]) = s;

  Region region;
  region.source = file;
  std::vector<bool> used(n_segments, false);
  std::int32_t ring_index = 0;
  for (std::int64_t s0 = 0; s0 < n_segments; ++s0) {
    if (used[s0]) continue;
    region.begin_ring(false, RingSource{-1, 0, ring_index++});
    std::int64_t s = s0, v = segments[s0].a;
    while (!used[s]) {
      used[s] = true;
      region.add_point(xy[v], segments[s].marker, file_id[v]);
      v = segments[s].a == v ? segments[s].b : segments[s].a;  // the segment's other end
      s = first_seg[v] == s ? second_seg[v] : first_seg[v];
    }
    region.end_ring();
  }

  // Holes: Triangle's hole points. Roles here come from nesting (even-odd); hole points
  // are only cross-checked by validation.
  if (in.next_line()) {
    const auto n_holes = in.records(in.get<std::int64_t>(0, "hole count"), 3, "hole");
    region.hole_points.reserve(static_cast<std::size_t>(n_holes));
    for (std::int64_t h = 0; h < n_holes; ++h) {
      in.require_line("a hole line");
      region.hole_points.push_back({in.get<double>(1, "hole x"), in.get<double>(2, "hole y")});
    }
    // Regional attributes and area constraints: Triangle's, not used by a quad mesher, but
    // their count is checked like every other so that a corrupt one is reported.
    if (in.next_line()) {
      const auto n_regions =
          in.records(in.get<std::int64_t>(0, "regional attribute count"), 4, "regional attribute");
      for (std::int64_t r = 0; r < n_regions; ++r) {
        in.require_line("a regional attribute line");
        in.get<double>(1, "region x");
        in.get<double>(2, "region y");
        in.get<double>(3, "regional attribute");
      }
      if (n_regions > 0)
        ctx.log(fmt::format("{}: {} regional attributes ignored", file, n_regions));
    }
  }
  std::int64_t unused = 0;
  for (auto d : degree) unused += d == 0;
  if (unused) ctx.log(fmt::format("{}: {} vertices on no segment were ignored", file, unused));
  region.ring_roles_from_nesting = true;
  return region;
}

}  // namespace paraquad
