#!/usr/bin/env bash
# Builds and runs every test (README's test command; CI runs exactly this):
#  1. the Release build and its test suite (unit, end-to-end, the bad-input corpus);
#  2. the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/);
#  3. every libFuzzer target for 60 s against its checked-in corpus (scripts/fuzz.sh).
# Set ROUGHLABEL_TEST_STAGES to a subset of "release asan fuzz" to run only some stages.
set -euo pipefail
cd "$(dirname "$0")/.."
STAGES="${ROUGHLABEL_TEST_STAGES:-release asan fuzz}"
stage() { [[ " $STAGES " == *" $1 "* ]]; }
seconds() { date +%s; }
start=$(seconds)
if stage release; then
  ROUGHLABEL_BUILD_DIR=build scripts/build.sh
  ctest --test-dir build --output-on-failure -j2
  echo "test.sh: release stage passed ($(( $(seconds) - start )) s so far)"
fi
if stage asan; then
  # Leak checking stays on; third-party leaks at exit are suppressed by name (not ours).
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:suppressions=$PWD/scripts/sanitizers/lsan.supp"
  export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizers/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/sanitizers/ubsan.supp"
  ROUGHLABEL_BUILD_DIR=build-asan scripts/build.sh -DROUGHLABEL_SANITIZE=ON \
    -DROUGHLABEL_BUILD_BENCHMARKS=OFF
  ctest --test-dir build-asan --output-on-failure -j2
  echo "test.sh: asan stage passed ($(( $(seconds) - start )) s so far)"
fi
if stage fuzz; then
  scripts/fuzz.sh 60
  echo "test.sh: fuzz stage passed ($(( $(seconds) - start )) s so far)"
fi
echo "test.sh: all stages passed in $(( $(seconds) - start )) s"
