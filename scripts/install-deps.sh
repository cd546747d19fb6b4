#!/usr/bin/env bash
# Installs every Debian 12 package paraquad needs to build, test, benchmark and demo.
# Non-interactive and idempotent: quiet (one line) when everything is already present.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config make git
  # geometry and GIS
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev
  libgdal-dev gdal-bin python3-gdal libproj-dev proj-bin zlib1g-dev
  libnetcdf-dev
  # parallelism and partitioning (later stages)
  libtbb-dev libmetis-dev libopenmpi-dev openmpi-bin liblbfgs-dev
  coinor-libcbc-dev coinor-libcgl-dev coinor-libosi-dev coinor-libclp-dev coinor-libcoinutils-dev
  # output, command line, formatting
  libcairo2-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  gmsh python3 python3-numpy python3-meshio python3-matplotlib python3-netcdf4
  # the library's Python module (pybind11), its tests (pytest, shapely polygons), its pip
  # install into a virtual environment (setuptools, wheel, venv), and the API reference
  pybind11-dev python3-dev python3-pytest python3-shapely python3-setuptools python3-wheel
  python3-venv doxygen
  # fuzzing (make fuzz): Debian's default clang (14 in bookworm) and its libFuzzer and
  # sanitizer runtimes, which clang does not pull in without recommends; llvm for
  # llvm-symbolizer (sanitizer reports with file and line)
  clang libclang-rt-14-dev llvm
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
