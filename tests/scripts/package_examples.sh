#!/bin/sh
# The C++ package as a user gets it (ctest package.InstallAndBuildExamples): install the build into a scratch
# prefix, configure + build examples/ against it (a consumer project that only calls find_package(hot)),
# run the three programs, and run the Python examples against the installed module.
#   package_examples.sh BUILD_DIR SOURCE_DIR CMAKE [PYTHON PYTHON_INSTALL_DIR]
set -eu
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) cmake=$3 python=${4:-} pydir=${5:-}
prefix=$build/_install
consumer=$build/_examples
rm -rf "$prefix" "$consumer"
"$cmake" --install "$build" --prefix "$prefix" > "$build/_install.log"
test -f "$prefix/lib/cmake/hot/hotConfig.cmake"
test -f "$prefix/include/hot/optimize/optimize.hpp"
# only the installed prefix: nothing of the source or build tree may leak into the consumer
"$cmake" -S "$src/examples" -B "$consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix"
if grep -q "$src/include" "$consumer/build.ninja"; then
  echo "the consumer build uses the source tree's headers" >&2
  exit 1
fi
"$cmake" --build "$consumer" -j 2
"$consumer/triangulate_stats" 100 > "$consumer/stats.json"
grep -q '"simplices"' "$consumer/stats.json"
"$consumer/mesh_weights" "$src/tests/data/io/tets.mesh" "$consumer/tets_weights.mesh"
"$consumer/optimize_disk" 150 "$consumer/disk.mesh"
test -s "$consumer/disk.mesh" && test -s "$consumer/disk.sol"
if [ -n "$python" ]; then
  site=$prefix/$pydir
  case $pydir in /*) site=$pydir ;; esac
  PYTHONPATH=$site "$python" -c "import hot, sys; assert hot.__file__.startswith('$site'), hot.__file__"
  for example in triangulate_stats mesh_weights optimize_disk; do
    PYTHONPATH=$site "$python" "$src/examples/python/$example.py" > "$consumer/$example.py.out"
  done
  PYTHONPATH=$site "$python" "$src/examples/python/mesh_weights.py" "$consumer/tets_weights.mesh" > /dev/null
  # the pip route (setup.py drives the same CMake; this build directory is reused, so it takes seconds),
  # offline, into a target directory (Debian's pip refuses the system interpreter: PEP 668)
  if "$python" -m pip --version > /dev/null 2>&1; then
    rm -rf "$build/_pip"
    # the README's line as printed, DIR replaced (pip: the pip of this python)
    line=$(grep -o '`pip install [^`]*`' "$src/README.md" | head -n 1 | tr -d '`')
    case $line in *" --target DIR ."*) ;; *) echo "README: no 'pip install ... --target DIR .' line" >&2; exit 1 ;; esac
    args=$(printf '%s\n' "${line#pip }" | sed "s| DIR | $build/_pip |")
    # shellcheck disable=SC2086
    (cd "$src" && HOT_CMAKE_BUILD_DIR=$build "$python" -m pip $args) > "$build/_pip.log" 2>&1 ||
      { cat "$build/_pip.log" >&2; exit 1; }
    PYTHONPATH=$build/_pip "$python" -c "import hot, sys; assert hot.__file__.startswith('$build/_pip'), hot.__file__; hot.stats(hot.read('$src/tests/data/io/tets.mesh'))"
    test -f "$build/_pip/hot/_hot.pyi" && test -f "$build/_pip/hot/py.typed"
  fi
fi
echo "package and examples: ok"
