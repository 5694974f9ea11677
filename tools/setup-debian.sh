#!/usr/bin/env bash
# Installs every Debian package anv1 needs to build, test and train, and builds the newer OpenCV that
# CMake prefers (tools/setup-opencv.sh; ANV1_OPENCV=system skips it). Idempotent; uses sudo when not root.
#
# On a fresh machine the packages OpenCV's build needs go first; the build then runs while apt installs
# the rest (torch, MuJoCo, MPI, Slurm, clang, ...), which is mostly unpacking, and this script waits for
# it at the end. Which packages are there when OpenCV configures changes nothing: with all of them there
# its configure takes no optional feature beyond those its recipe names (.cache/opencv/configure.log:
# Media I/O the four libraries below, no Video I/O backend, pthreads), and fewer cannot add one.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
# What tools/setup-opencv.sh builds with: the toolchain, curl and python3 for the download, and the
# image libraries its codecs link.
OPENCV_PKGS=(build-essential cmake ninja-build pkg-config git curl ca-certificates python3
             libjpeg-dev libpng-dev libwebp-dev zlib1g-dev)
PKGS=(libeigen3-dev libopencv-dev libbox2d-dev libgtest-dev libgmock-dev
      libmujoco-dev libqhull-dev libgl-dev libopengl-dev libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
      libcli11-dev nlohmann-json3-dev libssl-dev openssl clang libclang-rt-14-dev libopenmpi-dev openmpi-bin
      slurmd slurmctld slurm-client munge
      python3-dev python3-venv python3-numpy python3-torch python3-onnx python3-matplotlib python3-pil)

updated=0
install_missing() {  # install_missing PKG...: those of them not installed yet
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "setup: installing ${missing[*]}" >&2
  if [ "$updated" = 0 ]; then
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
    updated=1
  fi
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

install_missing "${OPENCV_PKGS[@]}"
# A session of its own, so that the trap below can end the whole build (cmake, ninja, the compilers).
setsid bash "$(dirname "$0")/setup-opencv.sh" >/dev/null &
opencv=$!
# The rest; should it fail, the OpenCV build is not left running behind this script.
trap 'kill -- "-$opencv" 2>/dev/null || true' EXIT
install_missing "${PKGS[@]}"
wait "$opencv"
trap - EXIT
