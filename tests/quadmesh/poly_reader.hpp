// A minimal Triangle .poly reader for the mesher's tests and probe (the project's own
// reader lives in paraquad_io, which the mesher tests do not link): vertices, segments
// walked into closed rings, ring roles from nesting (validation assigns them).
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "region/region.hpp"

namespace paraquad::testing {

inline Region read_poly_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) {
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  }
  std::size_t at = 0;
  auto next = [&]() -> std::istringstream {
    if (at >= lines.size()) throw std::runtime_error(path + ": unexpected end");
    return std::istringstream(lines[at++]);
  };
  std::int64_t nv = 0;
  next() >> nv;
  std::vector<Point> xy(nv);
  std::int64_t first = 0;
  for (std::int64_t v = 0; v < nv; ++v) {
    std::int64_t id = 0;
    auto in = next();
    in >> id >> xy[v].x >> xy[v].y;
    if (v == 0) first = id;
  }
  std::int64_t ns = 0, nm = 0;
  {
    auto in = next();
    in >> ns >> nm;
  }
  struct Seg {
    std::int64_t a, b;
    std::int32_t tag;
  };
  std::vector<Seg> seg(ns);
  std::vector<std::int64_t> s1(nv, -1), s2(nv, -1);
  for (std::int64_t s = 0; s < ns; ++s) {
    std::int64_t id = 0;
    std::int32_t tag = 1;
    auto in = next();
    in >> id >> seg[s].a >> seg[s].b;
    if (nm > 0) in >> tag;
    seg[s].a -= first;
    seg[s].b -= first;
    seg[s].tag = tag;
    for (auto v : {seg[s].a, seg[s].b}) (s1[v] < 0 ? s1[v] : s2[v]) = s;
  }
  Region region;
  region.source = path;
  std::vector<bool> used(ns, false);
  std::int32_t ring = 0;
  for (std::int64_t s0 = 0; s0 < ns; ++s0) {
    if (used[s0]) continue;
    region.begin_ring(false, RingSource{-1, 0, ring++});
    std::int64_t s = s0, v = seg[s0].a;
    while (!used[s]) {
      used[s] = true;
      region.add_point(xy[v], seg[s].tag, v);
      v = seg[s].a == v ? seg[s].b : seg[s].a;
      s = s1[v] == s ? s2[v] : s1[v];
    }
    region.end_ring();
  }
  region.ring_roles_from_nesting = true;
  return region;
}

/// The tests' compact ring files (tests/quadmesh/data/*.rings): "origin X0 Y0" (metres),
/// then per ring "ring N" and N lines "dx dy [tag]" in centimetres from the origin. Ring
/// roles from nesting.
inline Region read_rings_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot open " + path);
  Region region;
  region.source = path;
  double x0 = 0, y0 = 0;
  std::int64_t left = 0;
  std::int32_t ring = 0;
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    if (line.rfind("origin", 0) == 0) {
      std::string word;
      in >> word >> x0 >> y0;
    } else if (line.rfind("ring", 0) == 0) {
      if (ring > 0) region.end_ring();
      std::string word;
      in >> word >> left;
      region.begin_ring(false, RingSource{-1, 0, ring++});
    } else {
      double dx = 0, dy = 0;
      std::int32_t tag = 1;
      in >> dx >> dy;
      if (!(in >> tag)) tag = 1;
      region.add_point({x0 + dx / 100.0, y0 + dy / 100.0}, tag);
      --left;
    }
  }
  if (ring > 0) region.end_ring();
  region.ring_roles_from_nesting = true;
  return region;
}

}  // namespace paraquad::testing
