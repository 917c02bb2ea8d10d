#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) in build-fuzz and runs each for
# SECONDS_PER_TARGET seconds on a copy of its checked-in corpus fuzz/corpus/<target>/.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [--jobs N] [--merge] [--only TARGET]
#
#   SECONDS_PER_TARGET  default 60
#   --jobs N            run N targets at the same time (default 1)
#   --merge             afterwards, add the new inputs that reach new coverage to
#                       fuzz/corpus/<target>/ (libFuzzer -merge=1); never done otherwise
#   --only TARGET       run one target (rig_yaml, cloud, csv, ros_msg)
#
# Prints per target: seconds, executions (libFuzzer's stat::number_of_executed_units),
# corpus size, result. Exits 1 when any target crashed, leaked, timed out (-timeout=10 s per
# input, see below) or went over -rss_limit_mb=2048; the crashing input is kept in
# $ROUGHLABEL_FUZZ_OUT/<target>/ (default build-fuzz/fuzz-out) with the log.
# ROUGHLABEL_FUZZ_TIMEOUT overrides the 10 s per input (libFuzzer measures wall time, so on a
# machine starved by other jobs a long run at nice 19 needs more, e.g. 60).
# Needs the packages of scripts/install_deps.sh (clang, libclang-rt-14-dev).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"

SECONDS_PER_TARGET=60
JOBS=1
MERGE=0
ONLY=""
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) JOBS="$2"; shift 2 ;;
    --jobs=*) JOBS="${1#--jobs=}"; shift ;;
    --merge) MERGE=1; shift ;;
    --only) ONLY="$2"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    [0-9]*) SECONDS_PER_TARGET="$1"; shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$SECONDS_PER_TARGET$JOBS" in *[!0-9]*) echo "fuzz.sh: seconds and --jobs take whole numbers" >&2; exit 2 ;; esac

BUILD_DIR="${ROUGHLABEL_FUZZ_BUILD_DIR:-build-fuzz}"
OUT="${ROUGHLABEL_FUZZ_OUT:-$BUILD_DIR/fuzz-out}"
TIMEOUT="${ROUGHLABEL_FUZZ_TIMEOUT:-10}"
TARGETS=(rig_yaml cloud csv ros_msg)
if [ -n "$ONLY" ]; then TARGETS=("$ONLY"); fi

for tool in clang clang++ cmake; do
  command -v "$tool" > /dev/null || { echo "fuzz.sh: $tool not found: run scripts/install_deps.sh" >&2; exit 1; }
done

# A minimal build: only the libraries the targets need, no tests, no benchmarks.
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  GENERATOR=()
  if command -v ninja > /dev/null; then GENERATOR=(-G Ninja); fi
  LAUNCHER=()
  if command -v ccache > /dev/null; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" "${GENERATOR[@]}" "${LAUNCHER[@]}" \
    -DCMAKE_BUILD_TYPE=Release -DROUGHLABEL_FUZZ=ON -DBUILD_TESTING=OFF \
    -DROUGHLABEL_BUILD_BENCHMARKS=OFF > "$BUILD_DIR.configure.log" 2>&1 ||
    { cat "$BUILD_DIR.configure.log" >&2; exit 1; }
fi
BUILD_TARGETS=()
for t in "${TARGETS[@]}"; do BUILD_TARGETS+=("${t}_fuzz"); done
cmake --build "$BUILD_DIR" -j2 --target "${BUILD_TARGETS[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# run_target NAME: fuzzes a copy of the corpus; writes $OUT/NAME/{log,result}.
run_target() {
  local name="$1" dir="$OUT/$1"
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  if [ -d "fuzz/corpus/$name" ]; then cp -r "fuzz/corpus/$name/." "$dir/corpus/"; fi
  local dict=()
  if [ -f "fuzz/$name.dict" ]; then dict=(-dict="$ROOT/fuzz/$name.dict"); fi
  local start rc=0
  start=$(date +%s)
  "$BUILD_DIR/fuzz/${name}_fuzz" -max_total_time="$SECONDS_PER_TARGET" -timeout="$TIMEOUT" \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/artifacts/" \
    "${dict[@]}" "$dir/corpus" > "$dir/log" 2>&1 || rc=$?
  local secs=$(( $(date +%s) - start ))
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log" | tail -1 | grep -o '[0-9]*$' || true)
  local files
  files=$(find "$dir/corpus" -type f | wc -l)
  local result="ok"
  if [ "$rc" -ne 0 ]; then result="FAILED (exit $rc; input in $dir/artifacts/, log $dir/log)"; fi
  printf '%-9s %6ss  %12s executions  %6s corpus files  %s\n' \
    "$name" "$secs" "${execs:-?}" "$files" "$result" > "$dir/result"
  return "$rc"
}

echo "fuzz.sh: ${#TARGETS[@]} targets x ${SECONDS_PER_TARGET}s, $JOBS at a time, output in $OUT"
for t in "${TARGETS[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  run_target "$t" &
done
wait || true
failed=0
for t in "${TARGETS[@]}"; do
  if [ ! -f "$OUT/$t/result" ] || ! grep -q ' ok$' "$OUT/$t/result"; then failed=1; fi
done

printf '%-9s %7s  %12s %-11s  %6s\n' target seconds executions "" corpus
for t in "${TARGETS[@]}"; do cat "$OUT/$t/result" 2> /dev/null || echo "$t: no result"; done
if [ "$failed" -ne 0 ]; then
  for t in "${TARGETS[@]}"; do
    if ! grep -q ' ok$' "$OUT/$t/result" 2> /dev/null; then
      echo "---- $t: end of $OUT/$t/log" >&2
      if ! grep -E 'ERROR|SUMMARY|runtime error|Test unit written|#[0-9] ' "$OUT/$t/log" | head -30 >&2; then
        tail -5 "$OUT/$t/log" >&2
      fi
    fi
  done
  echo "fuzz.sh: FAILED (reproduce: $BUILD_DIR/fuzz/<target>_fuzz <input>)" >&2
  exit 1
fi

if [ "$MERGE" -eq 1 ]; then
  for t in "${TARGETS[@]}"; do
    mkdir -p "fuzz/corpus/$t"
    "$BUILD_DIR/fuzz/${t}_fuzz" -merge=1 -timeout=10 -rss_limit_mb=2048 "fuzz/corpus/$t" \
      "$OUT/$t/corpus" > "$OUT/$t/merge.log" 2>&1
    echo "merged $t: $(find "fuzz/corpus/$t" -type f | wc -l) corpus files"
  done
fi
echo "fuzz.sh: every target ran clean"
