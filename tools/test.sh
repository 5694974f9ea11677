#!/usr/bin/env bash
# The README's test command: sets up a fresh Debian 12 machine, builds the C++ and the Python package
# once, runs every C++ and Python test, then builds again with AddressSanitizer +
# UndefinedBehaviorSanitizer and runs the C++ tests there too.
#   tools/test.sh            everything
#   ANV1_SKIP_ASAN=1 ...     skip the sanitizer pass (quicker local runs)
#   ANV1_SKIP_FUZZ=1 ...     skip the 30 s libFuzzer run of the NAOqi decoders
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)

bash tools/setup-debian.sh
bash tools/setup-python.sh

echo "== build (Release) and install the Python package into .venv"
# One build folder for everything: scikit-build-core configures and builds build/ (the libraries, the
# CLI, the tests, the benchmarks and the extension modules) and installs the package from it.
CMAKE_BUILD_PARALLEL_LEVEL="$jobs" .venv/bin/python -m pip install --no-build-isolation --disable-pip-version-check \
  --config-settings=build-dir=build --config-settings=cmake.define.ANV1_WERROR=ON \
  --config-settings=cmake.define.ANV1_BUILD_TESTS=ON --config-settings=cmake.define.ANV1_BUILD_BENCH=ON .
echo "== tests (Release)"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600
echo "== Python tests"
# The extension modules are not loaded under the sanitizers: the Python tests run in this pass only.
ANV1_CLI="$root/build/apps/anv1/anv1" ANV1_REQUIRE_CLI=1 .venv/bin/python -m pytest -q tests/python

if [ "${ANV1_SKIP_FUZZ:-0}" != 1 ] && command -v clang++ >/dev/null; then
  echo "== fuzz the NAOqi decoders (20 s), the TLS transport (8 s) and the JSON readers (15 s) with libFuzzer"
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DANV1_BUILD_TESTS=OFF -DANV1_BUILD_BENCH=OFF >/dev/null
  cmake --build build-fuzz -j "$jobs" --target anv1_fuzz_decoders anv1_fuzz_tls anv1_fuzz_json
  mkdir -p build-fuzz/corpus build-fuzz/corpus-tls build-fuzz/corpus-json
  build-fuzz/fuzz/anv1_fuzz_decoders -max_total_time=20 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    build-fuzz/corpus 2>&1 | tail -n 12
  build-fuzz/fuzz/anv1_fuzz_tls -max_total_time=8 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    build-fuzz/corpus-tls 2>&1 | tail -n 12
  # Seeded with a file the readers take: the shipped model card.
  cp models/locnet.json build-fuzz/corpus-json/
  build-fuzz/fuzz/anv1_fuzz_json -max_total_time=15 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    build-fuzz/corpus-json 2>&1 | tail -n 12
fi

if [ "${ANV1_SKIP_ASAN:-0}" != 1 ]; then
  echo "== build (ASan + UBSan)"
  # -O1 -g1: half the compile time of RelWithDebInfo's -O2 -g under the sanitizers (47 s against 24 s for
  # conventions_test.cpp), with line tables left for the reports' stack traces.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DANV1_SANITIZE=ON -DANV1_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  echo "== tests (ASan + UBSan)"
  # Mesa's llvmpipe JIT keeps allocations for the life of the process; suppress only those leaks.
  export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=0"
  export ASAN_OPTIONS="detect_odr_violation=0:abort_on_error=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # The MPI tests (label mpi) stay in the Release pass above: LeakSanitizer would report Open MPI's own
  # allocations. Both labels are named, since gtest_discover_tests keeps only the first of a label list.
  # So do the packaging tests (label install: the installed package configured, built against and run
  # by outside projects), which check CMake's files, not memory, and here cost 80 s of rebuilding.
  ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 900 -LE "nosanitize|mpi|install"
fi
