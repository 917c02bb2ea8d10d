#!/bin/bash
# One calibration ablation on a simulated session: calibrate with a flagfile, label with the
# result and with the true rig and trajectory, and report the rig errors against the truth and
# the IMU-label agreement (issue 7's measures).
#
#   scripts/calibration_experiment.sh SESSION_DIR FLAGFILE [NAME]
#
# SESSION_DIR is what `roughlabel simulate --out SESSION_DIR` wrote. Results go to
# SESSION_DIR/experiments/NAME/ (NAME defaults to the flagfile's name), the summary line to
# stdout and to SESSION_DIR/experiments/NAME/summary.txt. The truth labels are made once, in
# SESSION_DIR/labels_truth. ROUGHLABEL overrides the binary (default: build/apps/roughlabel).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${ROUGHLABEL:-$here/../build/apps/roughlabel}"
if [ $# -lt 2 ]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 1
fi
abspath() { (cd "$(dirname "$1")" && echo "$(pwd)/$(basename "$1")"); }
for f in "$1/session.bag" "$1/rig_nominal.yaml" "$1/truth/rig.yaml" "$2"; do
  [ -e "$f" ] || { echo "calibration_experiment: $f does not exist" >&2; exit 1; }
done
session="$(abspath "$1")"
flags="$(abspath "$2")"
name="${3:-$(basename "$flags" .flags)}"
# Flagfiles include each other by repository-relative paths (gflags resolves them from the
# working directory).
cd "$here/.."
out="$session/experiments/$name"
rm -rf "$out"
mkdir -p "$out"
quiet=(--overlays=false --plots=false --progress=false)

"$bin" calibrate --flagfile="$flags" --bag "$session/session.bag" \
  --rig "$session/rig_nominal.yaml" --out "$out/C.yaml" > "$out/calibrate.log"
if [ ! -d "$session/labels_truth" ]; then
  tmp="$(mktemp -d "$session/labels_truth.tmp.XXXXXX")"
  "$bin" label --bag "$session/session.bag" --rig "$session/truth/rig.yaml" \
    --trajectory "$session/truth/trajectory.csv" --out "$tmp" "${quiet[@]}" > /dev/null
  # Another experiment may have finished first: keep its labels (the same bytes).
  mv -T "$tmp" "$session/labels_truth" 2> /dev/null || rm -rf "$tmp"
fi
"$bin" label --bag "$session/session.bag" --rig "$session/rig_nominal.yaml" \
  --calibration "$out/C.yaml" --trajectory "$out/trajectory.csv" --out "$out/labels" \
  "${quiet[@]}" > /dev/null
"$bin" evaluate --gt "$session/labels_truth" --pred "$out/labels" --num_classes 5 --ignore -1 \
  --allow_unpaired --json_file "$out/evaluate.json" > /dev/null
errors="$("$here/rig_errors.py" "$session/truth/rig.yaml" "$out/C.yaml")"
agreement="$("$here/label_agreement.py" "$out/evaluate.json")"
seconds="$(python3 -c 'import json,sys; print("%.1f" % json.load(open(sys.argv[1]))["total_time_s"])' \
  "$out/calibration_report.json")"
echo "$name: $errors; IMU-label agreement $agreement %; calibrate $seconds s" | tee "$out/summary.txt"
