// The subregions of a partition (pipeline/subregions.hpp): the passes of
// pipeline/subregions_detail.hpp, in order.
#include "pipeline/subregions.hpp"

#include <cmath>
#include <optional>

#include "pipeline/subregions_detail.hpp"

namespace paraquad {

Subregions build_subregions(const Region& region, const Tessellation& t, const Partition& partition,
                            double h, const Region* input, const SizeFunction* field,
                            const LatticeFrame* lattice) {
  using namespace subregions_detail;
  const SeparatorCurves curves = separator_curves(t, partition);
  const bool laying = lattice && !field && lattice->h == h;  // align_curves_to_lattice runs
  // Laid curves between two coastal parts may be odd (align_curves_to_lattice); a part that
  // then has no region segment to split for parity (its only contact with the coast snapped
  // away: random coast seed 28, -k 64) sends the whole pass back to even curves.
  if (laying) {
    try {
      return build_subregions_with(region, t, partition, curves, h, input, field, lattice,
                                   curves_between_coastal_parts(t, partition, curves));
    } catch (const OddPartWithoutRegionSegment&) {
    }
  }
  Subregions even =
      build_subregions_with(region, t, partition, curves, h, input, field, lattice,
                            std::vector<std::uint8_t>(curves.curve_vertices.size(), 0));
  even.lattice_even_fallback = laying ? 1 : 0;
  return even;
}

namespace subregions_detail {

Subregions build_subregions_with(const Region& region, const Tessellation& t,
                                 const Partition& partition, const SeparatorCurves& curves,
                                 double h, const Region* input, const SizeFunction* field,
                                 const LatticeFrame* lattice,
                                 const std::vector<std::uint8_t>& odd_allowed) {
  Subregions out;
  out.n_curves = static_cast<std::int64_t>(curves.curve_vertices.size());
  const BoundaryLinks links = boundary_links(region, t);
  SnapPolicy snap_policy;
  // Seamless: an end within h/2 of a region vertex (the nearest one, at spacing h) moves onto
  // it, so that the coast's segments either side keep their spacing and its rows run on to
  // the separator (builtin:pipe, k 64: boundary singular vertices 79 → 44, SJ min 0.51 →
  // 0.59; builtin:key 92 → 78).
  if (lattice && !field) snap_policy.snap_radius = {1.0, 2.0};
  std::vector<std::int64_t> snap_to = snap_curve_ends(t, region, curves, links, h, snap_policy,
                                                      out.snapped_endpoints, field, &partition);
  std::vector<std::int64_t> vertex_node = place_nodes(t, region, curves, links, snap_to, out);
  auto curve_nodes = sample_curves(t, curves, snap_to, vertex_node, h, out, field, &links);
  auto turned = orthogonalise_curve_ends(t, curves, links, snap_to, curve_nodes, h, out, field);
  if (lattice && !field && lattice->h == h) {
    // Laid curves are off their polyline, as turned ends are: the chord repair puts a curve
    // with a crossing chord back on it.
    const auto laid = align_curves_to_lattice(region, vertex_node, curve_nodes, *lattice,
                                              LatticePolicy{}, odd_allowed, out);
    for (std::size_t c = 0; c < laid.size(); ++c) turned[c] |= laid[c];
  }
  // Ends on the input ring, and parity splits preferring segments whose midpoint lies on
  // it: within on_boundary_tolerance (a billionth of its diagonal, at least 4 ulps).
  std::optional<BoundaryIndex> input_index;
  std::optional<InputRings> input_rings;
  double on_input_tolerance = 0.0;
  std::vector<std::int64_t> ends_left_off;
  if (input) {
    input_index.emplace(*input);
    if (input->n_rings() == region.n_rings()) input_rings.emplace(*input, region);
    const Box b = region_bounds(*input);
    on_input_tolerance = on_boundary_tolerance(b);
    // An end nearer than a hundredth of that stays where it is (rings kept as given: the
    // same bytes as before ends were moved).
    if (input_rings)
      move_ends_onto_input(t, region, *input, *input_rings, links, vertex_node, snap_to,
                           curve_nodes, on_input_tolerance, 0.01 * on_input_tolerance, out,
                           &ends_left_off);
  }
  snap_needle_ends(t, curves, links, snap_to, vertex_node, curve_nodes, ends_left_off, out);
  out.repaired_curves =
      repair_crossing_chords(t, curves, snap_to, links, vertex_node, turned, out, curve_nodes);
  build_part_rings(region, t, partition, curves, links, vertex_node, curve_nodes,
                   input_index ? &*input_index : nullptr, on_input_tolerance, out,
                   input_rings ? &*input_rings : nullptr);
  return out;
}

}  // namespace subregions_detail

}  // namespace paraquad
