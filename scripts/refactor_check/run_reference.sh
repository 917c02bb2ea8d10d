#!/usr/bin/env bash
# Usage: run_reference.sh BUILD_DIR OUT_DIR [--skip-calibrate]
# A behaviour check for refactors: runs a fixed set of commands (two simulated sessions, the
# calibration of one with one thread, five label variants, the Jackal bag, dataset, evaluate,
# inspect) with the roughlabel of BUILD_DIR (a build folder inside a checkout). Run it with the
# old and the new build, then compare_outputs.sh OLD NEW (bytes) and compare_calibration.py
# OLD NEW (numbers, 1e-9). About 5 minutes on 2 cores.
set -euo pipefail
B=$(realpath "$1")/apps/roughlabel
O=$(realpath -m "$2")
SRC=$(cd "$(dirname "$(realpath "$1")")" && pwd)
rm -rf "$O"; mkdir -p "$O"
S=" --duration_s 20 --rest_s 0.5 --camera_width 512 --camera_height 272 --camera_fx 300 --camera_fy 300 --truth_label_rows 150 --time_offset_s 0.035"
cd "$O"
$B simulate --out sim --seed 3 $S --threads 2 > simulate.stdout
$B simulate --out sim8 --seed 1 --duration_s 8 --threads 2 > simulate8.stdout
if [ "${2:-}" != "--skip-calibrate" ] && [ "${3:-}" != "--skip-calibrate" ]; then
  $B calibrate --bag sim/session.bag --rig sim/rig_nominal.yaml --out cal/C.yaml --threads 1 --json > calibrate.json
fi
$B label --bag sim/session.bag --rig sim/rig_nominal.yaml --out lab_nom --threads 2 --p2p --progress=false > label_nom.stdout
if [ -f cal/C.yaml ]; then
  $B label --bag sim/session.bag --rig sim/rig_nominal.yaml --calibration cal/C.yaml --trajectory cal/trajectory.csv --out lab_cal --threads 2 --progress=false > label_cal.stdout
fi
$B label --bag sim8/session.bag --rig sim8/truth/rig.yaml --trajectory sim8/truth/trajectory.csv --out lab8 --threads 2 --p2p --p2p_mode max --imu_classes fine --progress=false > label8.stdout
$B label --bag sim8/session.bag --rig sim8/rig_nominal.yaml --out lab8_idx --sync index --imu_filter sma_raw --path_clip thesis --progress=false --max_frames 20 > label8_idx.stdout
(cd $SRC && $B label --flagfile=configs/label_jackal.flags --out "$OLDPWD/jackal" --progress=false) > jackal.stdout
$B dataset --labels lab_nom,lab8_idx --out ds --subimage_width 400 --subimage_height 200 --patch_region_width 300 --patch_region_height 150 > dataset.stdout
$B evaluate --gt sim --pred lab_nom --json eval.json --allow_unpaired --subdir labels_p2p > evaluate.stdout
$B inspect sim/session.bag --json > inspect.json
echo "reference run done: $O"
