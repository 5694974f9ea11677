#!/usr/bin/env bash
# The README's test command: sets up a fresh Debian 12 machine, builds the C++ and the Python package
# once, runs every C++ and Python test, then builds again with AddressSanitizer +
# UndefinedBehaviorSanitizer (clang), fuzzes from that build and runs the C++ tests there too.
#   tools/test.sh            everything
#   ANV1_SKIP_ASAN=1 ...     skip the sanitizer pass and the fuzzing from its build (quicker local runs)
#   ANV1_SKIP_FUZZ=1 ...     skip the 43 s libFuzzer run (the NAOqi decoders, TLS, the JSON readers)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)

# Each phase's wall time, printed at the end (also when a phase fails), so that CI's log says where
# its minutes go.
phase_names=() phase_secs=() phase_start=$SECONDS
phase() {  # phase NAME: the next phase begins
  if [ ${#phase_names[@]} -gt 0 ]; then phase_secs+=($((SECONDS - phase_start))); fi
  phase_names+=("$1") phase_start=$SECONDS
  echo "== $1"
}
report_phases() {
  phase_secs+=($((SECONDS - phase_start)))
  echo "== wall time per phase"
  for i in "${!phase_names[@]}"; do printf '%6d s  %s\n' "${phase_secs[$i]}" "${phase_names[$i]}"; done
  printf '%6d s  in all\n' "$SECONDS"
}
trap report_phases EXIT

phase "set up the Debian packages and OpenCV"
bash tools/setup-debian.sh
phase "set up .venv"
bash tools/setup-python.sh

phase "build (Release) and install the Python package into .venv"
# One build folder for everything: scikit-build-core configures and builds build/ (the libraries, the
# CLI, the tests, the benchmarks and the extension modules) and installs the package from it.
CMAKE_BUILD_PARALLEL_LEVEL="$jobs" .venv/bin/python -m pip install --no-build-isolation --disable-pip-version-check \
  --config-settings=build-dir=build --config-settings=cmake.define.ANV1_WERROR=ON \
  --config-settings=cmake.define.ANV1_BUILD_TESTS=ON --config-settings=cmake.define.ANV1_BUILD_BENCH=ON .
phase "tests (Release)"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600
phase "Python tests"
# The extension modules are not loaded under the sanitizers: the Python tests run in this pass only.
ANV1_CLI="$root/build/apps/anv1/anv1" ANV1_REQUIRE_CLI=1 .venv/bin/python -m pytest -q tests/python

if [ "${ANV1_SKIP_ASAN:-0}" != 1 ]; then
  phase "build (ASan + UBSan, clang, with the libFuzzer targets)"
  # clang: 41 s against gcc's 55 s for apps/anv1/center.cpp under both sanitizers at -O1, and its build
  # carries the libFuzzer targets (fuzz/), so one sanitized build serves the tests and the fuzzing.
  # -O1 -g1 for the libraries (the tests' time is theirs), line tables for the reports' stack traces; the
  # CLI and the tests at -O0 (CMakeLists.txt, ANV1_ORCHESTRATION_OPT).
  cmake -S . -B build-asan -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DANV1_SANITIZE=ON -DANV1_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  if [ "${ANV1_SKIP_FUZZ:-0}" != 1 ]; then
    phase "fuzz the NAOqi decoders (20 s), the TLS transport (8 s) and the JSON readers (15 s) with libFuzzer"
    mkdir -p build-asan/corpus build-asan/corpus-tls build-asan/corpus-json
    build-asan/fuzz/anv1_fuzz_decoders -max_total_time=20 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
      build-asan/corpus 2>&1 | tail -n 12
    build-asan/fuzz/anv1_fuzz_tls -max_total_time=8 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
      build-asan/corpus-tls 2>&1 | tail -n 12
    # Seeded with a file the readers take: the shipped model card.
    cp models/locnet.json build-asan/corpus-json/
    build-asan/fuzz/anv1_fuzz_json -max_total_time=15 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
      build-asan/corpus-json 2>&1 | tail -n 12
  fi
  phase "tests (ASan + UBSan)"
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
