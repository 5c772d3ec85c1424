"""pip install --no-build-isolation .   (offline, Debian's setuptools + wheel): the Python package hot.

The extension hot._hot is built by hot's own CMake (target hot_python) -- no second build description. The
CMake build directory is $HOT_CMAKE_BUILD_DIR when set (e.g. an existing `build/`, which makes the install
take seconds), else build/pip (configured here without tests and benchmarks: a full CGAL build, minutes).
Debian 12's pip refuses to install into the system interpreter (PEP 668) without --break-system-packages;
use --target DIR, --prefix, --user or a virtualenv (README, "Python"). `cmake --install` is the primary route.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def version():
    for line in (ROOT / "CMakeLists.txt").read_text().splitlines():
        if line.startswith("project(hot VERSION "):
            return line.split()[2]
    raise RuntimeError("no project(hot VERSION ...) in CMakeLists.txt")


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(os.environ.get("HOT_CMAKE_BUILD_DIR", ROOT / "build" / "pip")).resolve()
        cache = build / "CMakeCache.txt"
        if cache.exists():
            configured = [l.split("=", 1)[1] for l in cache.read_text().splitlines()
                          if l.startswith("Python_EXECUTABLE:")]
            if configured and Path(configured[0]).resolve() != Path(sys.executable).resolve():
                raise RuntimeError(f"{build} is configured for {configured[0]}, not {sys.executable}: "
                                   "set HOT_CMAKE_BUILD_DIR to another directory")
        else:
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), *generator,
                                   "-DCMAKE_BUILD_TYPE=Release", "-DHOT_BUILD_TESTS=OFF", "-DHOT_BUILD_BENCH=OFF",
                                   f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "hot_python",
                               "-j", os.environ.get("JOBS", "2")])
        built = sorted((build / "python" / "hot").glob("_hot*.so"))
        if not built:
            raise RuntimeError(f"cmake built no hot._hot in {build / 'python' / 'hot'}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


# setuptools' own scratch space inside build/ (beside CMake's), not in the checkout
(ROOT / "build" / "setuptools").mkdir(parents=True, exist_ok=True)

setup(
    name="hot",
    version=version(),
    description="Hodge-optimized triangulations: regular triangulations, power diagrams, HOT energies",
    license="GPL-3.0-or-later",
    python_requires=">=3.9",
    install_requires=["numpy", "scipy"],
    extras_require={"meshio": ["meshio"]},
    packages=["hot"],
    package_dir={"hot": "python/hot"},
    package_data={"hot": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("hot._hot", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
    options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build/setuptools"}},
)
