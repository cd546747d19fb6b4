#include "quadmesh/quality.hpp"

#include <cmath>

namespace paraquad {

namespace {

double corner_sj(Point prev, Point v, Point next) {
  const Point e1 = next - v, e2 = prev - v;
  const double l = norm(e1) * norm(e2);
  return l > 0 ? cross(e1, e2) / l : -1.0;
}

}  // namespace

double scaled_jacobian(Point a, Point b, Point c, Point d) {
  return std::fmin(std::fmin(corner_sj(d, a, b), corner_sj(a, b, c)),
                   std::fmin(corner_sj(b, c, d), corner_sj(c, d, a)));
}

std::vector<double> scaled_jacobians(const QuadMesh& mesh) {
  std::vector<double> sj(mesh.quads.size());
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    const auto& v = mesh.quads[q];
    sj[q] = scaled_jacobian(mesh.coords[v[0]], mesh.coords[v[1]], mesh.coords[v[2]],
                            mesh.coords[v[3]]);
  }
  return sj;
}

}  // namespace paraquad
