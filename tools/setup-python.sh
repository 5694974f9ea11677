#!/usr/bin/env bash
# Creates .venv (Debian's python3, which owns python3-torch) with what the Python package and the tests
# need from PyPI: the build tools (scikit-build-core, nanobind), gymnasium and pytest; qi (a real libqi,
# the NAOqi peer), onnxruntime (LocNet's reference runtime), mujoco (PyPI's MuJoCo 3, loaded beside
# ours in one test, and through gymnasium's mujoco extra Hopper-v5), and the peers of the larger-task
# benchmark, pycma (cma) and PyGAD (bench/python/larger_tasks). Idempotent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
stamp="$venv/.anv1-peers-v3"
if [ -f "$stamp" ]; then exit 0; fi
# --system-site-packages: torch, onnx and numpy come from Debian, not PyPI (no CPU-only torch wheel).
/usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check \
  "qi==3.1.5" "onnxruntime>=1.16,<2" "numpy<2" \
  "scikit-build-core>=0.10" "nanobind>=2.4" "gymnasium[mujoco]>=1.0,<2" "pytest>=7" "mujoco>=3,<4" \
  "cma>=3.3,<5" "pygad>=3.3,<4"
# Hopper-v5 makes only with the mujoco extra's imageio, so the check makes one.
"$venv/bin/python" -c "import qi, onnxruntime, torch, onnx, nanobind, scikit_build_core, gymnasium, pytest, mujoco, \
cma, pygad; gymnasium.make('Hopper-v5').close()"
touch "$stamp"
