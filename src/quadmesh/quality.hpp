// paraquad — mesh validity and quality figures, exactly as SPEC §2 defines them.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "quadmesh/quad_mesh.hpp"
#include "region/sizing.hpp"
#include "region/region.hpp"

namespace paraquad {

/// Scaled Jacobian of the quad (a, b, c, d), counter-clockwise: the minimum over its four
/// corners of cross(next − v, prev − v) / (|next − v| |prev − v|). 1 for a rectangle,
/// ≤ 0 for an inverted or non-convex quad; a corner with a zero-length edge gives −1.
double scaled_jacobian(Point a, Point b, Point c, Point d);

/// Scaled Jacobian of every quad of the mesh, in quad order.
std::vector<double> scaled_jacobians(const QuadMesh& mesh);

/// A vertex whose number of incident quads is not the regular one.
struct SingularVertex {
  std::int64_t vertex;
  std::int32_t valence;  ///< incident quads
  bool on_boundary;
};

/// Everything `paraquad quality` reports about a mesh (SPEC §2, §4 "mesh").
struct MeshQuality {
  std::int64_t n_vertices = 0, n_quads = 0, n_non_quads = 0, inverted = 0;
  double sj_mean = 0, sj_std = 0, sj_min = 0;
  std::int64_t singularities = 0, singularities_boundary = 0;
  std::int64_t n_boundary_edges = 0, n_boundary_loops = 0;
  double mesh_area = 0;
  bool clockwise = false;  ///< the quads were clockwise: figures computed on the flipped mesh
  // Against a region (only when one was given):
  bool has_region = false;
  double region_area = 0, area_rel_diff = 0;
  std::int64_t boundary_vertices_off_region = 0;
  bool valid = false;
  std::vector<std::string> problems;  ///< why the mesh is not valid, one line each
  std::vector<double> quad_sj;        ///< per quad, after any flip
  std::vector<SingularVertex> singular_vertices;
};

/// The boundary loops of `edges` (each tail → head, the domain on its left) over the
/// vertices 0 .. n_vertices - 1, as assess_quality walks them: from the tail of every edge
/// not yet seen, along each vertex's first outgoing edge, until a vertex seen before or one
/// with none; `visit` gets each loop's vertices in order. Returns the number of vertices
/// with more than one outgoing edge.
std::int64_t walk_boundary_loops(std::span<const std::array<std::int64_t, 2>> edges,
                                 std::int64_t n_vertices,
                                 const std::function<void(std::span<const std::int64_t>)>& visit);

/// The quad count that a boundary vertex p1, between p0 and p2 in loop order, calls for:
/// its interior angle over 90°, rounded, at least 1.
int ideal_boundary_valence(Point p0, Point p1, Point p2);

/// Measures `mesh`. With `region` (non-null) also checks that the mesh boundary lies on the
/// region's boundary (to 1e-7 of the region's diagonal), has one loop per region ring, and
/// that the areas agree to `area_rtol` relative.
MeshQuality assess_quality(const QuadMesh& mesh, const Region* region, double area_rtol = 1e-9);

/// Edge length over the size at the edge's midpoint, over every edge of the mesh once.
struct EdgeSizeRatios {
  std::int64_t n_edges = 0;
  double p5 = 0, p50 = 0, p95 = 0;  ///< percentiles of the ratio
  double share_within = 0;          ///< share of edges with ratio in [0.7, 1.4]
};
EdgeSizeRatios edge_size_ratios(const QuadMesh& mesh, const Sizing& sizing);

}  // namespace paraquad
