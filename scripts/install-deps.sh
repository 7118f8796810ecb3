#!/usr/bin/env bash
# Installs the Debian 12 packages Ooze needs that are not installed yet, and
# unpacks Debian's Box2D source package into third_party/box2d
# (scripts/fetch-box2d-source.sh). Usage: scripts/install-deps.sh (uses sudo
# when not run as root)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  nlohmann-json3-dev libcli11-dev libbox2d-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang libclang-rt-14-dev
  libsdl2-dev libepoxy-dev libimgui-dev libstb-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri
  ffmpeg xvfb xauth xdotool python3 dpkg-dev
  chromium python3-websocket nodejs python3-vtk9 python3-meshio python3-numpy
  pybind11-dev python3-dev python3-pytest python3-matplotlib python3-h5py python3-distributed
)

"$(dirname "$0")/apt-install.sh" "${packages[@]}"
"$(dirname "$0")/fetch-box2d-source.sh"
