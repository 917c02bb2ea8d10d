#!/usr/bin/env bash
# Relabeling benchmark (issue 16, "relabeling is cheap"): on one simulated session (the default
# of `roughlabel simulate`: 20 s, 200 frames of 1024x544), the frames are extracted once
# (`label --frames F`), then each repetition times, in the same run and interleaved so that a
# change in the machine's load hits all of them alike:
#   - label_full:        today's `label` (decodes and re-encodes every RGB frame, overlays on);
#   - label_no_overlays: the same with --overlays=false;
#   - relabel:           `label --frames F --overlays=false` (a relabel writes labels only);
#   - relabel_no_occlusion: the same with --occlusion_check=false (the check needs each
#                        frame's depth, which the frames folder does not hold: it is read from
#                        the bag, issue 20 part 2).
# All with --threads 2. Prints the median wall time and frames/s of each (frames seen / wall
# time of the whole process), the median CPU time (user + sys: what the run costs whatever else
# the shared machine is doing) and the ratios relabel / label_full, relabel / label_no_overlays.
#
#   scripts/bench_relabel.sh [BUILD_DIR] [REPS]        (defaults: build, 3)
#
# Needs the roughlabel target built (cmake --build BUILD --target roughlabel). Set
# RELABEL_BENCH_SESSION=DIR to use an existing `roughlabel simulate` folder instead of
# simulating one (~20 s). The bag is read from the page cache after the first pass: the numbers
# are CPU cost; a cold disk comes on top for the full label (it reads every image).
set -euo pipefail

BUILD=${1:-build}
REPS=${2:-3}
RL="$BUILD/apps/roughlabel"
[ -x "$RL" ] || { echo "bench_relabel: $RL not built (cmake --build $BUILD --target roughlabel)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/roughlabel_bench_relabel.XXXXXX)
echo "bench_relabel: work dir $WORK, $REPS repetitions, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

SESSION=${RELABEL_BENCH_SESSION:-$WORK/session}
if [ -z "${RELABEL_BENCH_SESSION:-}" ]; then
  "$RL" simulate --out "$SESSION" --threads 2 > "$WORK/simulate.log"
fi
LABEL=("$RL" label --bag "$SESSION/session.bag" --rig "$SESSION/rig_nominal.yaml" --threads 2
       --progress=false)

wall() {  # wall TAG ARGS...: runs ARGS, appends "wall cpu" seconds to $WORK/TAG.txt
  local tag=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$WORK/$tag.time" "$@" > "$WORK/$tag.log"
  awk '{printf "%.2f %.2f\n", $1, $2 + $3}' "$WORK/$tag.time" >> "$WORK/$tag.txt"
}
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

# The extraction, once (it labels too: this is the session's first label run).
wall extract "${LABEL[@]}" --out "$WORK/extract" --frames "$WORK/frames" --overlays=false
frames=$(($(wc -l < "$WORK/extract/frames.csv") - 1))
echo "bench_relabel: $frames frames; first run (extracts + labels): wall, cpu $(cat "$WORK/extract.txt") s"

: > "$WORK/label_full.txt"; : > "$WORK/label_no_overlays.txt"; : > "$WORK/relabel.txt"
: > "$WORK/relabel_no_occlusion.txt"
for i in $(seq "$REPS"); do
  rm -rf "$WORK/full" "$WORK/plain" "$WORK/relabel" "$WORK/relabel_no_occlusion"
  wall label_full "${LABEL[@]}" --out "$WORK/full"
  wall label_no_overlays "${LABEL[@]}" --out "$WORK/plain" --overlays=false
  wall relabel "${LABEL[@]}" --out "$WORK/relabel" --frames "$WORK/frames" --overlays=false
  wall relabel_no_occlusion "${LABEL[@]}" --out "$WORK/relabel_no_occlusion" \
    --frames "$WORK/frames" --overlays=false --occlusion_check=false
done

# The relabel's outputs are the plain run's (images/ is the link).
for f in frames.csv metric.csv path.csv; do
  cmp -s "$WORK/plain/$f" "$WORK/relabel/$f" || { echo "bench_relabel: $f differs" >&2; exit 1; }
done

for tag in label_full label_no_overlays relabel relabel_no_occlusion; do
  s=$(cut -d' ' -f1 "$WORK/$tag.txt" | median)
  c=$(cut -d' ' -f2 "$WORK/$tag.txt" | median)
  awk -v tag="$tag" -v s="$s" -v c="$c" -v n="$frames" -v reps="$REPS" 'BEGIN {
    printf "RELABEL_RESULT %-17s median of %d: wall %6.2f s  %6.1f frames/s   cpu %6.2f s\n", tag, reps, s, n / s, c }'
done
full=$(cut -d' ' -f1 "$WORK/label_full.txt" | median)
plain=$(cut -d' ' -f1 "$WORK/label_no_overlays.txt" | median)
relabel=$(cut -d' ' -f1 "$WORK/relabel.txt" | median)
no_occ=$(cut -d' ' -f1 "$WORK/relabel_no_occlusion.txt" | median)
awk -v f="$full" -v p="$plain" -v r="$relabel" -v n="$no_occ" 'BEGIN {
  printf "RELABEL_RATIO relabel / label_full        = %.1fx faster\n", f / r
  printf "RELABEL_RATIO relabel / label_no_overlays = %.1fx faster\n", p / r
  printf "RELABEL_RATIO relabel_no_occlusion / relabel = %.1fx faster\n", r / n }'
echo "bench_relabel: load after $(cut -d' ' -f1-3 /proc/loadavg); raw numbers in $WORK"
