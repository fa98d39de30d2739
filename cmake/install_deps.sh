#!/usr/bin/env bash
# Installs the Debian 12 packages pcl_shape_motif builds and tests with.
# Idempotent: packages already present are left alone. Run as root or via sudo.
set -euo pipefail
packages=(
  build-essential cmake
  libpcl-dev libeigen3-dev libflann-dev
  libboost-dev libboost-graph-dev libboost-program-options-dev
  libgtest-dev
  # the test that checks the motif graphs' canonical form against nauty's
  # canonical labelling (test/motif/test_canonical_form_nauty.cpp)
  libnauty2-dev pkg-config
  zlib1g-dev
  nlohmann-json3-dev
  # the deep baselines (component deep): PyTorch 1.13's C++ API, and an
  # optimized BLAS behind Debian's generic libblas.so.3 (the reference BLAS
  # runs torch's fully connected layers several times slower)
  libtorch-dev libopenblas0-pthread
  # the Python module (pybind11, numpy) and its pytest suite
  pybind11-dev python3-dev python3-numpy python3-pytest
  # the Open3D interop test of the Python module (doc/python.md)
  python3-open3d
  # CI's format check (.clang-format, clang-format-14 --dry-run -Werror)
  clang-format-14
  # the API documentation (cmake --build build --target doc), warning-free in CI
  doxygen
  # CI's sanitizer + libFuzzer step (.ci/run, -DPCL_SHAPE_MOTIF_FUZZ=ON):
  # clang, its sanitizer/fuzzer runtimes and its OpenMP runtime.
  clang-14 libclang-rt-14-dev libomp-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install_deps: done"
