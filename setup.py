"""The setuptools side of pyproject.toml: builds the gesture extension module with CMake.

The module is the CMake target gesture_python (src/python), built in build-pip (or $GESTURE_PIP_BUILD_DIR) for
the Python that runs this, Release, without the test suites; CMAKE_ARGS adds CMake arguments (e.g.
-DCMAKE_CXX_COMPILER_LAUNCHER=ccache). The version is the CMake project's, so gesture.__version__, the package's
version and `gesture --version` agree. The module reads robots/, animations/ and models/ from this checkout
($GESTURE_ROOT overrides it), so keep the checkout where it is.
"""

import os
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def cmake_project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        match = re.search(r"project\(\s*\w+\s+VERSION\s+([0-9.]+)", f.read())
    if not match:
        raise RuntimeError("CMakeLists.txt: no project(... VERSION x.y.z)")
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("GESTURE_PIP_BUILD_DIR") or os.path.join(ROOT, "build-pip")
        configure = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     f"-DPython3_EXECUTABLE={sys.executable}", "-DGESTURE_WITH_PYTHON=ON",
                     "-DGESTURE_BUILD_TESTS=OFF", *shlex.split(os.environ.get("CMAKE_ARGS", ""))]
        if shutil.which("ninja") and not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            configure += ["-G", "Ninja"]
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", build_dir, "--target", "gesture_python", "-j", jobs], check=True)
        built = os.path.join(build_dir, "python")
        modules = [f for f in os.listdir(built) if f.startswith("gesture.") and f.endswith(".so")]
        if len(modules) != 1:
            raise RuntimeError(f"{built}: expected one gesture*.so, found {modules} (was Python's module found?)")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(built, modules[0]), target)
        # The type stub beside the module, where editors and type checkers look for it.
        shutil.copyfile(os.path.join(ROOT, "src", "python", "gesture.pyi"),
                        os.path.join(os.path.dirname(target), "gesture.pyi"))


# setuptools' own build folders inside the CMake one.
setup(version=cmake_project_version(), ext_modules=[Extension("gesture", sources=[])],
      cmdclass={"build_ext": CMakeBuild}, py_modules=[], options={"build": {"build_base": "build-pip/setuptools"}})
