#!/usr/bin/env bash
# Issue 20: footprint precision / recall per range bin, with and without the occlusion check.
# For each seed: simulate DURATION_S s (default camera), label with the true rig + trajectory
# and with the nominal rig, each with --occlusion_check on (default) and off, evaluate each
# against the session's truth/footprint and print one table row per (seed, rig, check):
# precision / recall per bin (0-5, 5-10, 10-20, >20 m, all), pixels removed by the check, and
# label wall time (frames/s). The labels carry their path points' times (--write_label_time),
# so each row also has the felt precision per bin (evaluation/felt_footprint.h: the seen
# ground under the vehicle when the label's point was driven), printed as a second table.
# docs/evaluation.md has the measured tables. A WORK_DIR/simS that already has truth/footprint
# (e.g. a link to a 60 s session) is used as it is.
#
#   scripts/footprint_experiment.sh [BUILD_DIR] [WORK_DIR] [SEEDS] [DURATION_S]
# defaults: build /tmp/footprint_experiment "1 2 3" 20. FOOTPRINTS="thesis metric" also labels
# with `--footprint metric` (default: thesis only); CHECKS="true" leaves out the runs without
# the occlusion check (default: "true false").
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
WORK="${2:-/tmp/footprint_experiment}"
SEEDS="${3:-1 2 3}"
DURATION="${4:-20}"
FOOTPRINTS="${FOOTPRINTS:-thesis}"
CHECKS="${CHECKS:-true false}"
BIN="$BUILD/apps/roughlabel"
[ -x "$BIN" ] || { echo "no $BIN: build it first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$WORK"
rows="$WORK/rows.tsv"
: > "$rows"
: > "$WORK/felt_rows.tsv"
for seed in $SEEDS; do
  sim="$WORK/sim$seed"
  if [ ! -d "$sim/truth/footprint" ]; then
    /usr/bin/time -f "%e %U %S" -o "$WORK/simulate_time_$seed.txt" \
      "$BIN" simulate --out "$sim" --overwrite --seed "$seed" --duration_s "$DURATION" \
      --threads 2 > /dev/null
    echo "simulate seed $seed: wall, user, sys s: $(cat "$WORK/simulate_time_$seed.txt")" >&2
  fi
  for rig in truth nominal; do
    if [ "$rig" = truth ]; then
      rig_args=(--rig "$sim/truth/rig.yaml" --trajectory "$sim/truth/trajectory.csv")
    else
      rig_args=(--rig "$sim/rig_nominal.yaml")
    fi
    for fp in $FOOTPRINTS; do
    for check in $CHECKS; do
      out="$WORK/labels/sim$seed/${rig}_${fp}_occlusion_$check"
      mkdir -p "$(dirname "$out")"
      /usr/bin/time -f "%e %U %S" -o "$out.time" "$BIN" label --bag "$sim/session.bag" "${rig_args[@]}" --out "$out" --overwrite \
        --occlusion_check=$check --footprint "$fp" --write_label_time --progress=false \
        --plots=false --overlays=false --threads 2 > /dev/null
      "$BIN" evaluate --allow_unpaired --gt "$sim" --pred "$out" --json "$out.eval.json" \
        > /dev/null
      python3 - "$seed" "$rig" "$fp" "$check" "$out" "$WORK/felt_rows.tsv" >> "$rows" <<'PY'
import json, sys
seed, rig, fp, check, out, felt_rows = sys.argv[1:]
wall, user, system = map(float, open(out + ".time").read().split()[-3:])
j = json.load(open(out + ".eval.json"))
e = j["footprint"]
m = json.load(open(out + "/manifest.json"))
frames = m["counts"]["frames"]
removed = m["counts"]["occlusion"]["pixels_removed"]
cells = e["bins"] + [e["all"]]
f = lambda x: "-" if x is None else "%.3f" % x
pr = " | ".join("%s / %s" % (f(c["precision"]), f(c["recall"])) for c in cells)
print("| %s | %s | %s | %s | %s | %d | %d | %.1f (%.1f s CPU) |" % (seed, rig, fp,
      "on" if check == "true" else "off", pr, e["all"]["labeled"], removed, frames / wall,
      user + system))
t = j["felt"]
felt = " | ".join(f(c["precision"]) for c in t["bins"] + [t["all"]])
with open(felt_rows, "a") as fr:
    fr.write("| %s | %s | %s | %s | %s | %.6f | %d | %d |\n" % (seed, rig, fp,
             "on" if check == "true" else "off", felt, t["all"]["precision"], t["all"]["timed"],
             t["all"]["felt"]))
PY
    done
    done
  done
done
echo "| seed | rig | footprint | occlusion | 0-5 m P / R | 5-10 m P / R | 10-20 m P / R | >20 m P / R | all P / R | labeled px | removed px | label frames/s (CPU) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
cat "$rows"
echo
echo "| seed | rig | footprint | occlusion | felt P 0-5 m | 5-10 m | 10-20 m | >20 m | all | all (6 digits) | timed px | felt px |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
cat "$WORK/felt_rows.tsv"
