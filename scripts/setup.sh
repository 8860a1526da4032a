#!/usr/bin/env bash
# Installs every Debian package ctap needs (safe to run twice), then configures and builds.
#   scripts/setup.sh            install packages, configure, build (Release) into build/
#   scripts/setup.sh --deps     install packages only
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git clang-format
  libeigen3-dev nlohmann-json3-dev libcli11-dev zlib1g-dev python3
  python3-dev pybind11-dev python3-numpy python3-pytest
  libjs-three chromium ffmpeg
  libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev libsuitesparse-dev
  libompl-dev ompl-demos
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libfcl-dev libccd-dev
  libceres-dev
  libmujoco-dev libqhull-dev libgl-dev libopengl-dev libegl-dev libegl-mesa0 libgles-dev
  libtorch-dev
  libopenblas0-pthread
  openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "${1:-}" = "--deps" ] && exit 0

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
