#!/usr/bin/env bash
# One-time set-up on Debian 12: install the packages, configure and build (Release) into build/.
# Safe to rerun: apt-get skips what is installed, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(
  build-essential cmake ninja-build pkg-config git
  libbullet-dev libeigen3-dev liburdfdom-dev libconsole-bridge-dev libassimp-dev
  libhdf5-dev libosmesa6-dev libopencv-dev
  catch2 libcli11-dev libbenchmark-dev
  python3 python3-h5py python3-numpy python3-dev pybind11-dev python3-pytest
  libtorch-dev nlohmann-json3-dev libopenblas0-openmp python3-torch ccache
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
# OpenBLAS (OpenMP) as the system BLAS: Debian's default reference BLAS makes torch 12-15x slower.
for lib in libblas.so.3 liblapack.so.3; do
  alt=$(update-alternatives --list "${lib}-x86_64-linux-gnu" 2>/dev/null | grep openblas-openmp | head -1 || true)
  if [ -n "$alt" ] && [ "$(readlink -f /etc/alternatives/${lib}-x86_64-linux-gnu)" != "$(readlink -f "$alt")" ]; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo update-alternatives --set "${lib}-x86_64-linux-gnu" "$alt" >&2
  fi
done
jobs=${PG_JOBS:-$(nproc)}
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" > /dev/null
ninja -C build -j "$jobs" >&2
