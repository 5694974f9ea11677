#!/usr/bin/env bash
# The README's main command: sets up a fresh Debian 12 machine, builds, and runs the paper's
# experiments on the embedded defaults (Box2D Flappy comparison, 9 centering runs on the simulated head).
#   tools/run.sh [OUT]      OUT defaults to runs/reproduce (a new folder each time: runs/reproduce-N)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)
bash tools/setup-debian.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs" --target anv1_cli
out=${1:-runs/reproduce}
if [ -z "${1:-}" ] && [ -e "$out" ]; then
  n=2
  while [ -e "$out-$n" ]; do n=$((n + 1)); done
  out="$out-$n"
fi
exec build/apps/anv1/anv1 reproduce --out "$out"
