#!/usr/bin/env bash
# Issue 20 part 1: the cost of depth fusion. `label --p2p --threads 2` on one simulated session
# (1024x544 frames), per-frame (--p2p_fusion=none) and fused (the default with a trajectory),
# alternated REPEATS times in the same run; prints each run's frames/s, the medians and the
# ratio fused / per-frame. Both use the true rig and trajectory (the poses do not change the cost).
#
#   scripts/bench_p2p_fusion.sh [BUILD_DIR] [WORK_DIR] [SEED] [DURATION_S] [REPEATS]
# defaults: build /tmp/bench_p2p_fusion 1 20 3. EXTRA="..." goes to the fused runs.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
WORK="${2:-/tmp/bench_p2p_fusion}"
SEED="${3:-1}"
DURATION="${4:-20}"
REPEATS="${5:-3}"
EXTRA="${EXTRA:-}"
BIN="$BUILD/apps/roughlabel"
[ -x "$BIN" ] || { echo "no $BIN: build it first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$WORK"
sim="$WORK/sim$SEED"
if [ ! -f "$sim/session.bag" ]; then
  "$BIN" simulate --out "$sim" --overwrite --seed "$SEED" --duration_s "$DURATION" \
    --threads 2 > /dev/null
fi
run() {  # name, extra args...; prints frames/s
  local name=$1; shift
  local out="$WORK/$name"
  local t0 t1
  rm -rf "$out"
  t0=$(date +%s.%N)
  "$BIN" label --bag "$sim/session.bag" --rig "$sim/truth/rig.yaml" \
    --trajectory "$sim/truth/trajectory.csv" --out "$out" --p2p --progress=false --threads 2 \
    "$@" > /dev/null
  t1=$(date +%s.%N)
  python3 -c "import json,sys; f=json.load(open('$out/manifest.json'))['counts']['frames']; print('%.3f' % (f / ($t1 - $t0)))"
}
per=() fused=()
for i in $(seq "$REPEATS"); do
  p=$(run per_frame --p2p_fusion=none)
  f=$(run fused $EXTRA)
  echo "run $i: per-frame $p frames/s, fused $f frames/s" >&2
  per+=("$p") fused+=("$f")
done
python3 - "${per[*]}" "${fused[*]}" <<'PY'
import statistics, sys
per = [float(x) for x in sys.argv[1].split()]
fused = [float(x) for x in sys.argv[2].split()]
mp, mf = statistics.median(per), statistics.median(fused)
print("label --p2p --threads 2, median of %d: per-frame %.2f frames/s, fused %.2f frames/s, "
      "ratio fused / per-frame %.2f" % (len(per), mp, mf, mf / mp))
PY
