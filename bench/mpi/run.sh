#!/usr/bin/env bash
# The MPI benchmark: one mpirun of 2 ranks that interleaves every configuration (1 rank x 1 thread,
# 1 rank x 2 threads, 2 ranks x 1 thread dynamic and static, communication alone) and writes one JSON.
#   bench/mpi/run.sh [BUILD_DIR] [OUT.json] [mpi_bench flags...]
set -euo pipefail
build=${1:-build}
out=${2:-/dev/stdout}
shift $(( $# > 2 ? 2 : $# ))
bin="$build/bench/mpi/mpi_bench"
[ -x "$bin" ] || { echo "run.sh: $bin not found (build with MPI installed)" >&2; exit 2; }
# --bind-to none: the two ranks and rank 0's two threads share the host's cores as the OS sees fit.
extra=()
if [ "$(id -u)" = 0 ]; then extra+=(--allow-run-as-root); fi
mpirun "${extra[@]}" --bind-to none -np 2 "$bin" "$@" > "$out"
