#!/usr/bin/env bash
# Issue 20 part 1: point-to-plane labels from fused depth against per-frame depth.
# For each seed: simulate DURATION_S s (default camera, truth from the noise-free depth),
# calibrate from the nominal rig, then label with --p2p four ways:
#   per_frame_cal   calibration + its trajectory, --p2p_fusion=none (the labels before issue 20)
#   fused_cal       calibration + its trajectory, fusion (the default there: auto -> window)
#   fused_nominal   nominal rig + dead reckoning, --p2p_fusion=window
#   fused_truth     true rig + true trajectory, fusion (the bound)
# and score each p2p label set against truth/terrain_p2p_class inside its own labeled region
# (evaluate --skip_unpredicted; truth 4 ignored). One table row per (seed, variant): global
# and class-average accuracy, mean IoU, coverage (valued p2p px / IMU-labeled px), frames/s.
#
#   scripts/p2p_fusion_experiment.sh [BUILD_DIR] [WORK_DIR] [SEEDS] [DURATION_S]
# defaults: build /tmp/p2p_fusion_experiment "1 2 3" 20. EXTRA="--p2p_fusion_frames_after 5"
# is passed to every fused label run.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
WORK="${2:-/tmp/p2p_fusion_experiment}"
SEEDS="${3:-1 2 3}"
DURATION="${4:-20}"
EXTRA="${EXTRA:-}"
BIN="$BUILD/apps/roughlabel"
[ -x "$BIN" ] || { echo "no $BIN: build it first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$WORK"
rows="$WORK/rows.tsv"
: > "$rows"
for seed in $SEEDS; do
  sim="$WORK/sim$seed"
  if [ ! -f "$sim/truth/frames.csv" ]; then
    "$BIN" simulate --out "$sim" --overwrite --seed "$seed" --duration_s "$DURATION" \
      --truth_p2p_source depth --threads 2 > /dev/null
  fi
  cal="$WORK/cal$seed/calibration.yaml"
  variants="per_frame_cal fused_cal fused_nominal fused_truth"
  if [ ! -f "$cal" ]; then
    mkdir -p "$(dirname "$cal")"
    if ! "$BIN" calibrate --bag "$sim/session.bag" --rig "$sim/rig_nominal.yaml" --out "$cal" \
      --threads 2 > /dev/null 2> "$WORK/cal$seed/calibrate.err"; then
      echo "| $seed | calibration refused: $(tail -1 "$WORK/cal$seed/calibrate.err" | cut -c1-80) | | | | | |" >> "$rows"
      variants="fused_nominal fused_truth"
    fi
  fi
  for variant in $variants; do
    case $variant in
      per_frame_cal) args=(--rig "$sim/rig_nominal.yaml" --calibration "$cal"
                       --trajectory "$(dirname "$cal")/trajectory.csv" --p2p_fusion=none) ;;
      fused_cal) args=(--rig "$sim/rig_nominal.yaml" --calibration "$cal"
                   --trajectory "$(dirname "$cal")/trajectory.csv" $EXTRA) ;;
      fused_nominal) args=(--rig "$sim/rig_nominal.yaml" --p2p_fusion=window $EXTRA) ;;
      fused_truth) args=(--rig "$sim/truth/rig.yaml" --trajectory "$sim/truth/trajectory.csv"
                     $EXTRA) ;;
    esac
    out="$WORK/labels/sim$seed/$variant"
    mkdir -p "$(dirname "$out")"
    /usr/bin/time -f "%e %U %S" -o "$out.time" "$BIN" label --bag "$sim/session.bag" \
      "${args[@]}" --out "$out" --overwrite --p2p --progress=false --plots=false \
      --overlays=false --threads 2 > /dev/null
    "$BIN" evaluate --gt "$sim" --pred "$out" --pred_subdir labels_p2p --allow_unpaired \
      --skip_unpredicted --json_file "$out.eval.json" > /dev/null
    python3 - "$seed" "$variant" "$out" >> "$rows" <<'PY'
import csv, json, sys
seed, variant, out = sys.argv[1:]
wall, user, system = map(float, open(out + ".time").read().split()[-3:])
e = json.load(open(out + ".eval.json"))
m = json.load(open(out + "/manifest.json"))
frames = m["counts"]["frames"]
labeled = valued = 0
for r in csv.DictReader(open(out + "/frames.csv")):
    labeled += max(0, int(r["labeled_pixels"]))
    valued += max(0, int(r.get("p2p_pixels") or 0))
g = lambda *k: next((e[x] for x in k if x in e), float("nan"))
print("| %s | %s | %.4f | %.4f | %.4f | %.3f | %.2f (%.0f s CPU) |" % (
    seed, variant, g("global_acc"), g("class_avg_acc"),
    g("mean_iou"), valued / max(labeled, 1), frames / wall, user + system))
PY
  done
done
echo "| seed | variant | global acc | class-avg acc | mIoU | coverage | label frames/s (CPU) |"
echo "|---|---|---|---|---|---|---|"
cat "$rows"
