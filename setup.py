"""pip install --no-build-isolation .  — builds the Python module paraquad with CMake.

The module (python/src/module.cpp, pybind11) and libparaquad.so are built by the project's
own CMake, in PARAQUAD_BUILD_DIR when set (an existing build tree, e.g. build/release:
only what is missing is built) or else in a fresh tree under setuptools' build_temp; the
package folder it makes (build/<...>/python/paraquad: __init__.py, _paraquad*.so,
libparaquad.so.*, libparaquad_ogr.so) is what gets installed. Nothing is downloaded:
Debian's pybind11, numpy and setuptools serve (a virtual environment made with
--system-site-packages sees them).
"""

import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        for line in f:
            if line.startswith("project(paraquad VERSION"):
                return line.split("VERSION")[1].split()[0]
    raise RuntimeError("CMakeLists.txt: no project version")


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("PARAQUAD_BUILD_DIR") or os.path.join(
            os.path.abspath(self.build_temp), "cmake")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call([
                "cmake", "-S", ROOT, "-B", build, "-G", "Ninja",
                "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_CXX_FLAGS_RELEASE=-O3 -DNDEBUG",
                "-DPARAQUAD_BUILD_TESTS=OFF", "-DPARAQUAD_BUILD_BENCH=OFF",
                "-DPARAQUAD_BUILD_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build, "--target", "paraquad_python"])
        package = os.path.join(build, "python", "paraquad")
        target = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(package):
            if name.endswith(".so") or ".so." in name or name == "__init__.py":
                shutil.copy2(os.path.join(package, name), os.path.join(target, name))


setup(
    name="paraquad",
    version=project_version(),
    description="Parallel all-quadrilateral meshing of large 2D regions",
    packages=["paraquad"],
    package_dir={"": "python"},
    ext_modules=[Extension("paraquad._paraquad", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.9",
    zip_safe=False,
)
