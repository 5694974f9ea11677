#!/usr/bin/env bash
# The README's test command: sets up a fresh Debian 12 machine, builds, runs every test, then builds
# again with AddressSanitizer + UndefinedBehaviorSanitizer and runs the tests there too.
#   tools/test.sh            everything
#   ANV1_SKIP_ASAN=1 ...     skip the sanitizer pass (quicker local runs)
#   ANV1_SKIP_FUZZ=1 ...     skip the 30 s libFuzzer run of the NAOqi decoders
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)

bash tools/setup-debian.sh
bash tools/setup-python.sh

echo "== build (Release)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DANV1_WERROR=ON >/dev/null
cmake --build build -j "$jobs"
echo "== tests (Release)"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600

if [ "${ANV1_SKIP_FUZZ:-0}" != 1 ] && command -v clang++ >/dev/null; then
  echo "== fuzz the NAOqi decoders (libFuzzer, 30 s)"
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DANV1_BUILD_TESTS=OFF -DANV1_BUILD_BENCH=OFF >/dev/null
  cmake --build build-fuzz -j "$jobs" --target anv1_fuzz_decoders
  mkdir -p build-fuzz/corpus
  build-fuzz/fuzz/anv1_fuzz_decoders -max_total_time=30 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    build-fuzz/corpus 2>&1 | tail -n 12
fi

if [ "${ANV1_SKIP_ASAN:-0}" != 1 ]; then
  echo "== build (ASan + UBSan)"
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANV1_SANITIZE=ON -DANV1_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  echo "== tests (ASan + UBSan)"
  # Mesa's llvmpipe JIT keeps allocations for the life of the process; suppress only those leaks.
  export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=0"
  export ASAN_OPTIONS="detect_odr_violation=0:abort_on_error=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # nosanitize: among others the MPI tests (label mpi), left to the Release pass above, since
  # LeakSanitizer would report Open MPI's own allocations.
  ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 900 -LE "nosanitize"
fi
