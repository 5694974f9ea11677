#!/usr/bin/env bash
# Installs every Debian package anv1 needs to build, test and train, then builds the newer OpenCV that
# CMake prefers (tools/setup-opencv.sh; ANV1_OPENCV=system skips it). Idempotent; uses sudo when not root.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
PKGS=(build-essential cmake ninja-build pkg-config git curl ca-certificates
      libeigen3-dev libopencv-dev libjpeg-dev libpng-dev libwebp-dev zlib1g-dev libbox2d-dev libgtest-dev libgmock-dev
      libmujoco-dev libqhull-dev libgl-dev libopengl-dev libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
      libcli11-dev nlohmann-json3-dev libssl-dev openssl clang libclang-rt-14-dev libopenmpi-dev openmpi-bin
      slurmd slurmctld slurm-client munge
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
bash "$(dirname "$0")/setup-opencv.sh" >/dev/null
