#!/usr/bin/env bash
# The Flappy peer bench: installs flappy-bird-gymnasium 0.4.0 (and pygame, its dependency) from PyPI into
# a virtual environment of its own, .cache/flappy-peer (the project's .venv stays as it is), then runs
# flappy_peer.py against the build's flappy_throughput.
#   bench/flappy_peer/run.sh [BUILD_DIR] [flappy_peer.py flags...]      (BUILD_DIR: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
shift || true
venv=$root/.cache/flappy-peer
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check flappy-bird-gymnasium==0.4.0
exec "$venv/bin/python" "$root/bench/flappy_peer/flappy_peer.py" \
  --throughput "$build/bench/flappy_throughput/flappy_throughput" "$@"
