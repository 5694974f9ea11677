#!/usr/bin/env bash
# Creates .venv (Debian's python3, which owns python3-torch) with the small PyPI test peers:
# qi (a real libqi, the NAOqi peer) and onnxruntime (LocNet's reference runtime). Idempotent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
stamp="$venv/.anv1-peers-v1"
if [ -f "$stamp" ]; then exit 0; fi
# --system-site-packages: torch, onnx and numpy come from Debian, not PyPI (no CPU-only torch wheel).
/usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check "qi==3.1.5" "onnxruntime>=1.16,<2" "numpy<2"
"$venv/bin/python" -c "import qi, onnxruntime, torch, onnx" 
touch "$stamp"
