// paraquad — the QuadMesh: the product of every meshing stage.
//
// A struct of arrays. Vertex v is at coords[v]; quad q is quads[q] (four vertex ids,
// counter-clockwise); vertex_tag[v] is 0 for an interior vertex and the boundary tag of
// the region segment it lies on otherwise; quad_part[q] is the part (subregion) that
// produced quad q (0 for a sequential mesh). boundary_edges lists the mesh edges on the
// region boundary (oriented with the domain on their left) with their boundary tag and
// the region ring they belong to, so that writers can emit tagged boundary curves.
// Ids are 64-bit: meshes of 10^9 quads are in scope.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace paraquad {

struct QuadMesh {
  std::vector<Point> coords;
  std::vector<std::array<std::int64_t, 4>> quads;
  std::vector<std::int32_t> vertex_tag;  ///< per vertex: 0 interior, >0 boundary tag
  std::vector<std::int32_t> quad_part;   ///< per quad
  std::vector<std::array<std::int64_t, 2>> boundary_edges;
  std::vector<std::int32_t> boundary_edge_tag;   ///< per boundary edge
  std::vector<std::int32_t> boundary_edge_ring;  ///< per boundary edge: region ring index
  std::int64_t n_non_quad_elements = 0;          ///< 2D elements read that were not quads
  std::string crs;                               ///< as the region's, "" for model units

  std::int64_t n_vertices() const { return static_cast<std::int64_t>(coords.size()); }
  std::int64_t n_quads() const { return static_cast<std::int64_t>(quads.size()); }
};

}  // namespace paraquad
