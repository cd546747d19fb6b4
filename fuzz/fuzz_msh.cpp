// libFuzzer harness: the Gmsh MSH reader (read_msh) and the figures `paraquad quality`
// computes on what it read (assess_quality without a region). Property: figures, or
// InputError (fuzz_support.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "io/mesh_io.hpp"
#include "quadmesh/quality.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace paraquad;
  const auto& path = fuzz::input_file(data, size, ".msh");
  fuzz::expect_clean("fuzz_msh", [&] {
    const QuadMesh mesh = read_msh(path);
    assess_quality(mesh, nullptr);
  });
  return 0;
}
