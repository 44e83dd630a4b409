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
  python3 python3-h5py python3-numpy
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
jobs=${PG_JOBS:-$(nproc)}
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
ninja -C build -j "$jobs" >&2
