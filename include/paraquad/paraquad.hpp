/// @file paraquad/paraquad.hpp
/// paraquad's library: parallel all-quadrilateral meshing of large 2D regions.
///
/// @code
/// #include <paraquad/paraquad.hpp>
/// paraquad::Region plate = paraquad::region_from_rings(
///     {{{0, 0}, {100, 0}, {100, 60}, {0, 60}}, {{40, 20}, {40, 40}, {60, 40}, {60, 20}}});
/// paraquad::MeshOptions options;
/// options.size = 2;
/// paraquad::Mesh mesh = paraquad::mesh(plate, options);
/// mesh.write("plate.msh");
/// @endcode
#pragma once

#include "paraquad/error.hpp"
#include "paraquad/mesh.hpp"
#include "paraquad/partition.hpp"
#include "paraquad/region.hpp"

namespace paraquad {
inline namespace api {

/// The library's version, e.g. "0.1.0" (the command line's --version).
PARAQUAD_API const char* version();

}  // namespace api
}  // namespace paraquad
