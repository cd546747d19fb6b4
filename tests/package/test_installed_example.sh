#!/usr/bin/env bash
# The installed CMake package (issue 23), as fmt tests its own: cmake --install of this
# build tree into a temporary prefix, then examples/mesh_plate configured and built against
# it from a separate build tree (find_package(paraquad CONFIG REQUIRED)), run, and its mesh
# checked by meshio. Usage: test_installed_example.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$1 source=$2 python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
for f in include/paraquad/paraquad.hpp lib/cmake/paraquad/paraquadConfig.cmake \
         lib/cmake/paraquad/paraquadConfigVersion.cmake lib/libparaquad.so \
         lib/libparaquad_ogr.so bin/paraquad; do
  test -e "$work/prefix/$f" || { echo "not installed: $f"; exit 1; }
done
# The public headers expose nothing of the libraries underneath.
if grep -nE '#include <(CGAL|boost|tbb|oneapi|gdal|ogr|mpi|nlohmann|fmt)' \
     "$work/prefix/include/paraquad/"*.hpp; then
  echo "a public header includes a dependency"; exit 1
fi
env -u CMAKE_CXX_COMPILER_LAUNCHER cmake -S "$source/examples/mesh_plate" -B "$work/example" \
  -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/example" >/dev/null
"$work/example/mesh_plate" "$work/plate.msh" | tee "$work/out.txt"
grep -q "valid yes" "$work/out.txt"
"$python" - "$work/plate.msh" <<'PY'
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
q = m.cells_dict["quad"]
p = m.points[q][..., :2]
x, y = p[..., 0], p[..., 1]
area = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y)
# The plate minus its 32-gon hole of radius 10.
expected = 100 * 60 - 0.5 * 32 * 100 * np.sin(2 * np.pi / 32)
assert abs(area - expected) < 1e-6 * expected, (area, expected)
print(f"installed example: {len(q)} quads, area {area:.6f} (expected {expected:.6f})")
PY
