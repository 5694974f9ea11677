#!/usr/bin/env bash
# Creates .venv (Debian's python3, which owns python3-torch) with what the Python package and the tests
# need from PyPI: the build tools (scikit-build-core, nanobind), gymnasium and pytest; qi (a real libqi,
# the NAOqi peer), onnxruntime (LocNet's reference runtime) and mujoco (PyPI's MuJoCo 3, loaded beside
# ours in one test). Idempotent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
stamp="$venv/.anv1-peers-v2"
if [ -f "$stamp" ]; then exit 0; fi
# --system-site-packages: torch, onnx and numpy come from Debian, not PyPI (no CPU-only torch wheel).
/usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check \
  "qi==3.1.5" "onnxruntime>=1.16,<2" "numpy<2" \
  "scikit-build-core>=0.10" "nanobind>=2.4" "gymnasium>=1.0,<2" "pytest>=7" "mujoco>=3,<4"
"$venv/bin/python" -c "import qi, onnxruntime, torch, onnx, nanobind, scikit_build_core, gymnasium, pytest, mujoco"
touch "$stamp"
