#!/usr/bin/env bash
# pip install --no-build-isolation of the Python module from the source tree (issue 23), in
# a virtual environment made with --system-site-packages (Debian's pybind11, numpy and
# setuptools), with no index (nothing downloaded); then imported from elsewhere and used.
# Usage: test_pip_install.sh SOURCE_DIR PYTHON [BUILD_DIR]: BUILD_DIR (PARAQUAD_BUILD_DIR)
# reuses a configured tree; without it setup.py builds its own.
set -euo pipefail
source=$1 python=$2 build=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv --system-site-packages "$work/venv"
PARAQUAD_BUILD_DIR=$build "$work/venv/bin/python" -m pip install -q --no-build-isolation \
  --no-index --no-deps "$source"
cd "$work"
"$work/venv/bin/python" - "$work" <<'PY'
import os, sys
import paraquad
# The installed package, not the source tree's or the build tree's.
assert paraquad.__file__.startswith(sys.argv[1]), paraquad.__file__
m = paraquad.mesh([[[0, 0], [10, 0], [10, 6], [0, 6]]], size=1, method="none")
assert m.report["mesh"]["valid"] and len(m.quads) == 60, (len(m.quads), m.report["mesh"])
m.write(os.path.join(sys.argv[1], "plate.nc"))  # UGRID: through the package's GDAL module
assert os.path.getsize(os.path.join(sys.argv[1], "plate.nc")) > 1000
print(f"pip-installed paraquad {paraquad.__version__} from {os.path.dirname(paraquad.__file__)}:"
      f" {len(m.quads)} quads")
PY
