#!/usr/bin/env bash
# Set up, build and run the whole FAST test suite: unit and validation tests (Release), then the
# unit tests again built with AddressSanitizer + UndefinedBehaviorSanitizer. About 20 minutes on a
# 2-core machine with a warm ccache, about 31 when the sanitizer objects must compile (the limit is
# 30). Exits non-zero if anything fails.
#   bash scripts/test.sh              # everything
#   FAST_SKIP_SANITIZE=1 bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

# warnings are errors in the test command's builds (a fresh clone configures them here)
export FAST_WERROR=ON
FAST_TARGETS=all bash scripts/setup.sh
bash scripts/check_format.sh || status_format=1
jobs=${FAST_JOBS:-$(nproc)}
export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1

echo "test: unit and validation tests (Release)"
status=${status_format:-0}
ctest --test-dir build -j "$jobs" -L unit --output-on-failure --timeout 1500 || status=1
# The validation tests are whole solver runs: CTest runs $jobs of them at once, so each gets one
# OpenMP thread (with the default of one thread per core, two runs on 2 cores took 417 s of CPU for
# 118 s of work: oversubscribed OpenMP threads spin while they wait).
OMP_NUM_THREADS=1 ctest --test-dir build -j "$jobs" -L validation --output-on-failure --timeout 1500 || status=1

if [ -z "${FAST_SKIP_SANITIZE:-}" ]; then
  echo "test: unit tests with AddressSanitizer + UndefinedBehaviorSanitizer"
  if [ ! -f build-asan/build.ninja ]; then
    cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
      -DFAST_SANITIZE=ON -DFAST_UNIT_ONLY=ON -DFAST_BUILD_BENCH=OFF >build-asan.cmake.log 2>&1 \
      || { cat build-asan.cmake.log >&2; exit 1; }
  fi
  cmake --build build-asan -j "$jobs" -- --quiet
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -j "$jobs" -L unit --output-on-failure --timeout 1500 || status=1
fi

echo "test: finished in $(( $(date +%s) - start )) s"
exit $status
