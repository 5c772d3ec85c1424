#!/usr/bin/env bash
# Installs the Debian packages hot needs, only those missing. Idempotent.
#   scripts/install-deps.sh          what `make run`, `make test` and `make sanitize` (gcc's ASan/UBSan) need
#   scripts/install-deps.sh --fuzz   that, plus clang and its libFuzzer runtime, for `make fuzz` only
set -euo pipefail
PKGS=(build-essential cmake ninja-build ccache pkg-config
      libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libtbb-dev
      libsuitesparse-dev libopenblas-dev libspectra-dev liblbfgspp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev pybind11-dev zlib1g-dev libnetcdf-dev
      python3-dev python3-pybind11 python3-numpy python3-scipy python3-pytest python3-meshio python3-vtk9
      python3-setuptools python3-wheel python3-pip gmsh python3-gmsh clang-format)
# python3-*: the Python module and its pytest suite; python3-vtk9 / python3-meshio / gmsh read what we write
# (and make .msh inputs) in the tests, as users' tools would; libnetcdf-dev: the MPAS-style dual mesh;
# clang-format (14): the house style's check (scripts/check-format.sh, ctest's Style.ClangFormat).
# libclang-rt-14-dev holds libclang_rt.fuzzer-x86_64.a (and clang's ASan/UBSan runtimes); it is only a
# Recommends of clang-14, which --no-install-recommends leaves out.
FUZZ_PKGS=(clang-14 libclang-rt-14-dev)
if [ "${1:-}" = "--fuzz" ]; then PKGS+=("${FUZZ_PKGS[@]}"); fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "installing: ${missing[*]}"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
