// Mesher step 7: local re-meshing of the spots a whole-region round left below a target.
//
// A quad that the clean-up and the optimisation cannot lift (a narrow channel one triangle
// wide, a pair of triangles whose union is not convex, a flat boundary corner) used to
// cost a whole-region round: refine the triangulation around it and mesh everything again
// (the Gulf of Mexico at 2 km: five rounds of 565 000 quads for a few dozen spots). Here
// the quads within a few vertex rings of such quads form patches; each patch is a polygon
// with holes whose boundary is made of mesh edges (an even number: it is all-quad), and the
// mesher itself meshes it again, with its own rounds, which cost what the patch costs. The
// new quads replace the patch's only when their smallest SJ is larger than the patch's
// was; the patch's boundary vertices and everything outside it do not move, so no quad
// outside changes and the mesh minimum never falls.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad::detail {

namespace {

/// The quad other than q that has the edge (a, b), or -1.
std::int64_t quad_across(const QuadMesh& mesh, const VertexQuads& around, std::int64_t q,
                         std::int64_t a, std::int64_t b) {
  for (auto i = around.start[a]; i < around.start[a + 1]; ++i) {
    const std::int64_t r = around.quad[i];
    if (r == q) continue;
    const auto& v = mesh.quads[r];
    for (int k = 0; k < 4; ++k)
      if ((v[k] == a && v[(k + 1) % 4] == b) || (v[k] == b && v[(k + 1) % 4] == a)) return r;
  }
  return -1;
}

/// One connected patch: its quads (ascending) and its boundary rings (global vertex ids, the
/// patch on their left: the outer ring counter-clockwise, holes clockwise).
struct Patch {
  std::vector<std::int64_t> quads;
  std::int32_t part = 0;  ///< quad_part of its first quad
  std::vector<std::vector<std::int64_t>> rings;
};

/// The patches around `seeds`: every quad within `rings` vertex rings of a seed, grown at
/// the vertices where the patch's boundary would touch itself (two boundary edges leaving
/// one vertex), split into edge-connected components. Deterministic (ascending ids).
std::vector<Patch> patches_around(const QuadMesh& mesh, const VertexQuads& around,
                                  const std::vector<std::int64_t>& seeds, int rings) {
  const auto nq = mesh.n_quads();
  std::vector<std::uint8_t> in(static_cast<std::size_t>(nq), 0);
  std::vector<std::int64_t> members, frontier;
  for (auto q : seeds)
    if (!in[q]) in[q] = 1, members.push_back(q), frontier.push_back(q);
  auto add_around = [&](std::int64_t v, std::vector<std::int64_t>& out) {
    for (auto i = around.start[v]; i < around.start[v + 1]; ++i)
      if (const std::int64_t r = around.quad[i]; !in[r])
        in[r] = 1, members.push_back(r), out.push_back(r);
  };
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<std::int64_t> next;
    for (auto q : frontier)
      for (auto v : mesh.quads[q]) add_around(v, next);
    frontier = std::move(next);
  }
  // The boundary edges (a -> b, the patch on their left), grown until no vertex has two.
  std::vector<std::array<std::int64_t, 2>> edges;
  for (int grow = 0;; ++grow) {
    edges.clear();
    std::sort(members.begin(), members.end());
    for (auto q : members) {
      const auto& v = mesh.quads[q];
      for (int k = 0; k < 4; ++k) {
        const auto a = v[k], b = v[(k + 1) % 4];
        const auto r = quad_across(mesh, around, q, a, b);
        if (r < 0 || !in[r]) edges.push_back({a, b});
      }
    }
    std::sort(edges.begin(), edges.end());
    std::vector<std::int64_t> pinched;
    for (std::size_t i = 1; i < edges.size(); ++i)
      if (edges[i][0] == edges[i - 1][0] && (pinched.empty() || pinched.back() != edges[i][0]))
        pinched.push_back(edges[i][0]);
    if (pinched.empty()) break;
    if (grow == 8) return {};  // a patch that keeps touching itself: left to the caller
    std::vector<std::int64_t> unused;
    for (auto v : pinched) add_around(v, unused);
  }
  // Edge-connected components (union-find over the members, by their shared edges).
  std::unordered_map<std::int64_t, std::size_t> local;
  for (std::size_t i = 0; i < members.size(); ++i) local[members[i]] = i;
  std::vector<std::size_t> parent(members.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t i = 0; i < members.size(); ++i) {
    const auto q = members[i];
    const auto& v = mesh.quads[q];
    for (int k = 0; k < 4; ++k) {
      const auto r = quad_across(mesh, around, q, v[k], v[(k + 1) % 4]);
      if (r < 0 || !in[r]) continue;
      const auto a = find(i), b = find(local[r]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<Patch> out;
  std::unordered_map<std::size_t, std::size_t> patch_of_root;
  std::vector<std::size_t> patch_of(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const auto root = find(i);
    auto [it, fresh] = patch_of_root.emplace(root, out.size());
    if (fresh) out.emplace_back().part = mesh.quad_part[members[i]];
    patch_of[i] = it->second;
    out[it->second].quads.push_back(members[i]);
  }
  // Rings: each boundary vertex has one outgoing boundary edge; a vertex's patch is that of
  // the quad the edge belongs to (any quad of the patch at it: the components share none).
  std::unordered_map<std::int64_t, std::int64_t> next_of;
  next_of.reserve(edges.size());
  for (const auto& e : edges) next_of.emplace(e[0], e[1]);
  for (const auto& e : edges) {
    if (!next_of.count(e[0])) continue;  // on a ring traced already
    // The patch of this edge: a member quad holding both ends.
    std::size_t p = 0;
    for (auto i = around.start[e[0]]; i < around.start[e[0] + 1]; ++i)
      if (const std::int64_t r = around.quad[i]; in[r]) {
        p = patch_of[local[r]];
        break;
      }
    std::vector<std::int64_t> ring;
    for (auto v = e[0];;) {
      const auto it = next_of.find(v);
      if (it == next_of.end()) break;  // back at the ring's start
      ring.push_back(v);
      v = it->second;
      next_of.erase(it);
    }
    out[p].rings.push_back(std::move(ring));
  }
  return out;
}

}  // namespace

MendFigures mend_quads(QuadMesh& mesh, const std::vector<std::int64_t>& seeds, int rings,
                       const std::string& source, const Sizing& sizing,
                       const MeshOptions& options) {
  MendFigures figures;
  if (seeds.empty()) return figures;
  auto patches = [&] {
    const auto around = vertex_quads(mesh);
    return patches_around(mesh, around, seeds, rings);
  }();
  MeshOptions sub = options;
  sub.rowless_vertices.clear();      // flags of the whole region's points, not a patch's
  sub.mend_patches = false;          // the patch's own rounds refine it; no patch of a patch
  sub.trim_heap_points = INT64_MAX;  // small meshes: nothing worth giving back
  struct Replacement {
    std::size_t patch;
    QuadMesh mesh;
  };
  std::vector<std::int64_t> ring_vertex;  // the patch region's points, as mesh vertices
  std::vector<Replacement> accepted;
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const auto& patch = patches[p];
    // A patch of half the mesh costs as much as a whole-region round: left to one.
    if (2 * static_cast<std::int64_t>(patch.quads.size()) > mesh.n_quads()) continue;
    ++figures.patches;
    Region region;
    region.source = fmt::format("{} (patch {})", source, p);
    region.crs = mesh.crs;
    for (std::size_t r = 0; r < patch.rings.size(); ++r) {
      const auto& ring = patch.rings[r];
      region.begin_ring(false, RingSource{-1, 0, static_cast<std::int32_t>(r)});
      for (auto v : ring) region.add_point(mesh.coords[v], 1);
      region.end_ring();
      // Holes run clockwise (the patch on their left).
      region.ring_is_hole.back() = ring_signed_area(region, static_cast<std::int64_t>(r)) < 0;
    }
    ring_vertex.clear();
    for (const auto& ring : patch.rings)
      ring_vertex.insert(ring_vertex.end(), ring.begin(), ring.end());
    double old_min = INFINITY;
    for (auto q : patch.quads) old_min = std::min(old_min, quad_sj(mesh, q));
    try {
      const Context quiet;
      const auto n_before = region.n_points();
      const auto summary = validate_region(region, quiet);
      if (region.n_points() != n_before || summary.rings_reversed != 0) continue;
      MeshStats stats;
      QuadMesh remeshed = mesh_prepared_region(region, sizing, sub, quiet, stats);
      // The patch's boundary, exactly (the mesher never moves it; checked, not assumed).
      bool same = region.n_points() == static_cast<std::int64_t>(ring_vertex.size()) &&
                  remeshed.n_vertices() >= region.n_points();
      for (std::int64_t i = 0; same && i < region.n_points(); ++i)
        same = remeshed.coords[i] == mesh.coords[ring_vertex[i]];
      if (!same) continue;
      double new_min = INFINITY;
      for (const double x : scaled_jacobians(remeshed)) new_min = std::min(new_min, x);
      if (!(new_min > old_min)) continue;
      accepted.push_back({p, std::move(remeshed)});
    } catch (const std::exception&) {
      continue;  // an invalid patch or one its mesher could not close: left as it was
    }
  }
  if (accepted.empty()) return figures;
  figures.replaced = static_cast<std::int64_t>(accepted.size());

  // Apply: the replaced patches' quads and inner vertices go, the others keep their order,
  // the new vertices and quads follow in patch order.
  const auto nv = mesh.n_vertices(), nq = mesh.n_quads();
  std::vector<std::uint8_t> drop_quad(static_cast<std::size_t>(nq), 0);
  std::vector<std::int8_t> vertex_state(static_cast<std::size_t>(nv), 0);  // 1 inner, 2 ring
  for (const auto& rep : accepted) {
    const auto& patch = patches[rep.patch];
    for (const auto& ring : patch.rings)
      for (auto v : ring) vertex_state[v] = 2;
    for (auto q : patch.quads) {
      drop_quad[q] = 1;
      for (auto v : mesh.quads[q])
        if (vertex_state[v] == 0) vertex_state[v] = 1;
    }
  }
  // In place (a second mesh beside the first was the Gulf of Mexico's peak at 2 km).
  const auto new_id = compact_mesh(
      mesh, [&](std::int64_t v) { return vertex_state[v] == 1; },
      [&](std::int64_t q) { return drop_quad[q] != 0; });
  // Room for the new ones at once (a doubling of the largest arrays otherwise).
  std::size_t more_vertices = 0, more_quads = 0;
  for (const auto& rep : accepted) {
    more_vertices += static_cast<std::size_t>(rep.mesh.n_vertices());
    more_quads += static_cast<std::size_t>(rep.mesh.n_quads());
  }
  mesh.coords.reserve(mesh.coords.size() + more_vertices);
  mesh.vertex_tag.reserve(mesh.vertex_tag.size() + more_vertices);
  mesh.quads.reserve(mesh.quads.size() + more_quads);
  mesh.quad_part.reserve(mesh.quad_part.size() + more_quads);
  for (const auto& rep : accepted) {
    const auto& patch = patches[rep.patch];
    std::vector<std::int64_t> id(static_cast<std::size_t>(rep.mesh.n_vertices()), -1);
    std::int64_t i = 0;
    for (const auto& ring : patch.rings)
      for (auto v : ring) id[i++] = new_id[v];
    for (; i < rep.mesh.n_vertices(); ++i) {
      id[i] = mesh.n_vertices();
      mesh.coords.push_back(rep.mesh.coords[i]);
      mesh.vertex_tag.push_back(0);
    }
    const auto part = patch.part;
    for (auto c : rep.mesh.quads) {
      for (auto& v : c) v = id[v];
      mesh.quads.push_back(c);
      mesh.quad_part.push_back(part);
    }
  }
  return figures;
}

}  // namespace paraquad::detail
