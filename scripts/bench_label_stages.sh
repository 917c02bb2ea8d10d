#!/usr/bin/env bash
# Per-stage time breakdown of `roughlabel label` (issue 19, "no stage that is accidentally
# serial"): on one simulated session (the default of `roughlabel simulate`: 20 s, 200 frames of
# 1024x544), each repetition runs, interleaved so that a change in the machine's load hits all
# of them alike:
#   - t1:     `label --threads 1 --timing`;
#   - t2:     `label --threads 2 --timing` (the baseline for the ratio is t1 of the same run);
#   - p2p_t1, p2p_t2: the same with --p2p --max_frames 40 (point-to-plane is slow).
# `--timing` prints LabelSummary::stages on stderr (pipeline/label_session.h): serial stages are
# wall seconds of the calling thread, job_* stages are summed over the pool's threads. For each
# stage the script prints the medians (s and ms per frame seen) of t1 and t2, the ratio t1 / t2
# (how much faster two threads make it) and the stage's share of t2's total. A wall stage with
# ratio ~1.0 and a large share is serial; job_* ratios ~1.0 are expected (summed work), the
# `frames` line shows whether the pool spread it.
#
#   scripts/bench_label_stages.sh [BUILD_DIR] [REPS] [OLD_BUILD_DIR]   (defaults: build, 3)
#
# With OLD_BUILD_DIR (another build of roughlabel, e.g. before a change) each repetition also
# runs old_t2 (its `label --threads 2 --timing`) and the report compares old_t2 with t2 stage by
# stage (ratio old_t2 / t2: how much faster the change made each stage), after checking that
# both wrote the same bytes.
#
# Needs the roughlabel target built. Set LABEL_STAGES_SESSION=DIR to use an existing
# `roughlabel simulate` folder instead of simulating one (~20 s). The bag is read from the page
# cache after the first pass: the numbers are CPU cost; a cold disk comes on top.
set -euo pipefail

BUILD=${1:-build}
REPS=${2:-3}
OLD=${3:-}
RL="$BUILD/apps/roughlabel"
[ -x "$RL" ] || { echo "bench_label_stages: $RL not built (cmake --build $BUILD --target roughlabel)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/roughlabel_bench_label_stages.XXXXXX)
echo "bench_label_stages: work dir $WORK, $REPS repetitions, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

SESSION=${LABEL_STAGES_SESSION:-$WORK/session}
if [ -z "${LABEL_STAGES_SESSION:-}" ]; then
  "$RL" simulate --out "$SESSION" --threads 2 > "$WORK/simulate.log"
fi
LABEL=("$RL" label --bag "$SESSION/session.bag" --rig "$SESSION/rig_nominal.yaml" --progress=false
       --timing)
CONFIGS=(t1 t2 p2p_t1 p2p_t2)
if [ -n "$OLD" ]; then
  [ -x "$OLD/apps/roughlabel" ] || { echo "bench_label_stages: $OLD/apps/roughlabel not built" >&2; exit 1; }
  CONFIGS=(t1 old_t2 t2 p2p_t1 p2p_t2)
fi
args_of() {
  case "$1" in
    t1) echo "--threads 1" ;;
    t2 | old_t2) echo "--threads 2" ;;
    p2p_t1) echo "--threads 1 --p2p --max_frames 40" ;;
    p2p_t2) echo "--threads 2 --p2p --max_frames 40" ;;
  esac
}

# run CONFIG: one label run; appends "seconds" per stage to $WORK/CONFIG.STAGE.txt and
# "wall cpu" of the whole process to $WORK/CONFIG.process.txt.
run() {
  local cfg=$1
  local cmd=("${LABEL[@]}")
  [ "$cfg" = old_t2 ] && cmd[0]="$OLD/apps/roughlabel"
  rm -rf "$WORK/out_$cfg"
  # shellcheck disable=SC2046
  /usr/bin/time -f "%e %U %S" -o "$WORK/$cfg.time" \
    "${cmd[@]}" --out "$WORK/out_$cfg" $(args_of "$cfg") > "$WORK/$cfg.log" 2> "$WORK/$cfg.err"
  awk '{printf "%.3f %.3f\n", $1, $2 + $3}' "$WORK/$cfg.time" >> "$WORK/$cfg.process.txt"
  awk -v dir="$WORK" -v cfg="$cfg" '$1 == "timing:" && $4 == "s" {
    print $3 >> (dir "/" cfg "." $2 ".txt") }
    $1 == "timing:" && $3 == "frames," { print $2 > (dir "/" cfg ".frames_seen") }' "$WORK/$cfg.err"
}
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

for _ in $(seq "$REPS"); do
  for cfg in "${CONFIGS[@]}"; do run "$cfg"; done
done

# One thread or two: the same bytes (the manifest records --threads).
for base in t1 p2p_t1; do
  diff -r -x manifest.json "$WORK/out_$base" "$WORK/out_${base%t1}t2" > /dev/null ||
    { echo "bench_label_stages: $base and ${base%t1}t2 outputs differ" >&2; exit 1; }
done
if [ -n "$OLD" ]; then
  diff -r -x manifest.json "$WORK/out_old_t2" "$WORK/out_t2" > /dev/null ||
    { echo "bench_label_stages: old_t2 and t2 outputs differ" >&2; exit 1; }
  # The manifests differ in --out only.
  diff <(sed 's/out_old_t2/out_t2/g' "$WORK/out_old_t2/manifest.json") "$WORK/out_t2/manifest.json" > /dev/null ||
    { echo "bench_label_stages: old_t2 and t2 manifests differ" >&2; exit 1; }
fi

STAGES=(total open read_signals compute_path setup_frames signal_outputs frames frame_read
        frame_label frame_wait job_images job_overlay job_p2p finish checksum)
report() {  # report A B TITLE
  local a=$1 b=$2
  local n; n=$(cat "$WORK/$b.frames_seen")
  local total_b; total_b=$(median < "$WORK/$b.total.txt")
  echo "LABEL_STAGES $3: $n frames, medians of $REPS (s, ms/frame); ratio = $a / $b; share = of $b's total"
  printf 'LABEL_STAGES   %-15s %9s %9s %9s %9s %7s %6s\n' stage "$a s" "$b s" "$a ms/f" "$b ms/f" ratio share
  for st in "${STAGES[@]}"; do
    local sa sb
    sa=$(median < "$WORK/$a.$st.txt"); sb=$(median < "$WORK/$b.$st.txt")
    awk -v st="$st" -v a="$sa" -v b="$sb" -v n="$n" -v tot="$total_b" 'BEGIN {
      r = b > 0 ? sprintf("%.2f", a / b) : "-"
      printf "LABEL_STAGES   %-15s %9.3f %9.3f %9.2f %9.2f %7s %5.1f%%\n", st, a, b, 1e3 * a / n, 1e3 * b / n, r, 100 * b / tot }'
  done
  local wa ca wb cb
  wa=$(cut -d' ' -f1 "$WORK/$a.process.txt" | median); ca=$(cut -d' ' -f2 "$WORK/$a.process.txt" | median)
  wb=$(cut -d' ' -f1 "$WORK/$b.process.txt" | median); cb=$(cut -d' ' -f2 "$WORK/$b.process.txt" | median)
  awk -v wa="$wa" -v ca="$ca" -v wb="$wb" -v cb="$cb" -v a="$a" -v b="$b" 'BEGIN {
    printf "LABEL_STAGES   process: %s wall %.2f s cpu %.2f s, %s wall %.2f s cpu %.2f s, wall ratio %.2f\n", a, wa, ca, b, wb, cb, wa / wb }'
}
report t1 t2 "label --threads 1 vs 2"
report p2p_t1 p2p_t2 "label --p2p --max_frames 40, --threads 1 vs 2"
[ -z "$OLD" ] || report old_t2 t2 "label --threads 2, $OLD vs $BUILD"
echo "bench_label_stages: load after $(cut -d' ' -f1-3 /proc/loadavg); raw numbers in $WORK"
