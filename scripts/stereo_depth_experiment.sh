#!/usr/bin/env bash
# Issue 18: stereo depth (SGBM at read) against the simulator's truth, beside the depth topic.
# Simulates one session with --depth_output both (the depth topic and the right camera of the
# same drive), then
#   1. build/bench/stereo_depth_bench --session: stereo depth and depth-topic depth against the
#      noise-free range of truth/range/ (label-row ground pixels), by true range: median and
#      90th percentile |error|, share of pixels with valid depth;
#   2. label --p2p (true rig and trajectory, per-frame p2p: --p2p_fusion=none, and the fused
#      default) from the depth topic (truth/rig.yaml) and from the stereo pair (the same rig
#      with `depth: ""`), each scored with evaluate --skip_unpredicted against the terrain truth.
#
#   scripts/stereo_depth_experiment.sh [BUILD_DIR] [WORK_DIR] [SEED] [DURATION_S] [BASELINE_M]
# defaults: build /tmp/stereo_depth_experiment 1 15 0.21. SIM_ARGS adds simulate flags, e.g.
# issue 18's case (a): SIM_ARGS="--camera_model plumb_bob --camera_distortion=-0.3,0.08,0.001,
# -0.001 --imu_rate_hz 100 --odom_rate_hz 10 --camera_rate_hz 15".
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
WORK="${2:-/tmp/stereo_depth_experiment}"
SEED="${3:-1}"
DURATION="${4:-15}"
BASELINE="${5:-0.21}"
BIN="$BUILD/apps/roughlabel"
BENCH="$BUILD/bench/stereo_depth_bench"
for b in "$BIN" "$BENCH"; do
  [ -x "$b" ] || { echo "no $b: build it first (cmake --build $BUILD --target roughlabel stereo_depth_bench)" >&2; exit 1; }
done
mkdir -p "$WORK"
sim="$WORK/sim$SEED"
if [ ! -f "$sim/truth/frames.csv" ]; then
  "$BIN" simulate --out "$sim" --overwrite --seed "$SEED" --duration_s "$DURATION" \
    --depth_output both --stereo_baseline_m "$BASELINE" --threads 2 ${SIM_ARGS:-} > /dev/null
fi
echo "## stereo depth vs truth (seed $SEED, ${DURATION} s, B $BASELINE m)"
"$BENCH" --session "$sim"
sed 's|depth: /camera/depth|depth: ""|' "$sim/truth/rig.yaml" > "$WORK/rig_stereo.yaml"
echo
echo "## p2p labels vs terrain truth"
echo "| depth | p2p | global acc | class-avg acc | mean IoU | coverage | label wall s |"
echo "|---|---|---|---|---|---|---|"
for source in depth stereo; do
  rig="$sim/truth/rig.yaml"
  [ "$source" = stereo ] && rig="$WORK/rig_stereo.yaml"
  for p2p in per_frame fused; do
    fusion=(--p2p_fusion=none)
    [ "$p2p" = fused ] && fusion=(--p2p_fusion=window)
    out="$WORK/labels_${source}_$p2p"
    /usr/bin/time -f "%e" -o "$out.time" "$BIN" label --bag "$sim/session.bag" --rig "$rig" \
      --trajectory "$sim/truth/trajectory.csv" --out "$out" --overwrite --p2p "${fusion[@]}" \
      --progress=false --plots=false --overlays=false --threads 2 > /dev/null
    "$BIN" evaluate --gt "$sim" --pred "$out" --pred_subdir labels_p2p --allow_unpaired \
      --skip_unpredicted --json_file "$out.eval.json" > /dev/null
    python3 - "$out.eval.json" "$source" "$p2p" "$(cat "$out.time")" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print("| %s | %s | %.4f | %.4f | %.4f | %.3f | %s |" % (sys.argv[2], sys.argv[3], e["global_acc"],
      e["class_avg_acc"], e["mean_iou"], e["coverage"]["fraction"], sys.argv[4]))
PY
  done
done
