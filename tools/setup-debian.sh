#!/usr/bin/env bash
# Installs every Debian package anv1 needs to build, test and train. Idempotent; uses sudo when not root.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
PKGS=(build-essential cmake ninja-build pkg-config git
      libeigen3-dev libopencv-dev libbox2d-dev libgtest-dev libgmock-dev
      libmujoco-dev libqhull-dev libgl-dev libopengl-dev libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
      libcli11-dev nlohmann-json3-dev clang libclang-rt-14-dev libopenmpi-dev openmpi-bin
      python3 python3-dev python3-venv python3-numpy python3-torch python3-onnx python3-matplotlib python3-pil)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
