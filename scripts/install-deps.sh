#!/usr/bin/env bash
# Installs the Debian packages hot needs, only those missing. Idempotent.
#   scripts/install-deps.sh          what `make run`, `make test` and `make sanitize` (gcc's ASan/UBSan) need
#   scripts/install-deps.sh --fuzz   that, plus clang and its libFuzzer runtime, for `make fuzz` only
set -euo pipefail
PKGS=(build-essential cmake ninja-build ccache pkg-config
      libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libtbb-dev
      libsuitesparse-dev libopenblas-dev libspectra-dev liblbfgspp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev pybind11-dev)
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
