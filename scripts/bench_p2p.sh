#!/usr/bin/env bash
# Point-to-plane roughness benchmark (issue 4): ours (organized frame and unorganized cloud, 1
# and 2 threads) vs PCL (KdTreeFLANN::radiusSearch + computePointNormal) vs CloudCompare's
# Roughness tool, on the same synthetic 1024x544 ground frame (~150 k points, r = 0.2 m), in
# one run. Prints medians and ratios.
#
#   scripts/bench_p2p.sh [BUILD_DIR] [REPS]        (defaults: build, 5)
#
# Needs the p2p_bench target built (cmake --build BUILD --target p2p_bench). CloudCompare is
# optional (ROUGHLABEL_WITH_CLOUDCOMPARE=1 scripts/install_deps.sh); without it only ours vs
# PCL is reported. Timings: single-thread ratios use CPU time (user + sys: the work done, robust
# on a shared machine); CloudCompare runs pinned to one core (taskset -c 0), and its roughness
# time is (run with -ROUGH) - (same run without -ROUGH), so loading/saving the ASCII file and
# start-up are not counted against it. Wall times are printed as well.
set -euo pipefail

BUILD=${1:-build}
REPS=${2:-5}
BENCH="$BUILD/bench/p2p_bench"
[ -x "$BENCH" ] || { echo "bench_p2p: $BENCH not built (cmake --build $BUILD --target p2p_bench)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/roughlabel_bench_p2p.XXXXXX)
echo "bench_p2p: work dir $WORK, $REPS repetitions"

"$BENCH" --benchmark_repetitions="$REPS" --write_asc="$WORK/frame.asc" | tee "$WORK/bench.txt"

median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

if ! command -v CloudCompare > /dev/null; then
  echo "bench_p2p: CloudCompare not installed: skipping it (ROUGHLABEL_WITH_CLOUDCOMPARE=1 scripts/install_deps.sh)"
  exit 0
fi

export HOME="$WORK/home" QT_QPA_PLATFORM=offscreen
mkdir -p "$HOME"
cc_run() {  # cc_run OUT_PREFIX [taskset args] -- extra CloudCompare args; prints "cpu wall"
  local tag=$1; shift
  /usr/bin/time -f "%U %S %e" -o "$WORK/$tag.time" "$@" > "$WORK/$tag.log" 2>&1
  awk '{printf "%.3f %.3f\n", $1 + $2, $3}' "$WORK/$tag.time"
}
: > "$WORK/cc1.txt"; : > "$WORK/cc0.txt"; : > "$WORK/cc2.txt"
for i in $(seq "$REPS"); do
  cc_run rough1 taskset -c 0 CloudCompare -SILENT -AUTO_SAVE OFF -O "$WORK/frame.asc" -ROUGH 0.2 \
    -C_EXPORT_FMT ASC -PREC 9 -SAVE_CLOUDS FILE "$WORK/frame_cc.asc" >> "$WORK/cc1.txt"
  cc_run noop1 taskset -c 0 CloudCompare -SILENT -AUTO_SAVE OFF -O "$WORK/frame.asc" \
    -C_EXPORT_FMT ASC -PREC 9 -SAVE_CLOUDS FILE "$WORK/frame_noop.asc" >> "$WORK/cc0.txt"
  cc_run rough2 CloudCompare -SILENT -AUTO_SAVE OFF -O "$WORK/frame.asc" -ROUGH 0.2 \
    -C_EXPORT_FMT ASC -PREC 9 -SAVE_CLOUDS FILE "$WORK/frame_cc2.asc" >> "$WORK/cc2.txt"
done
cc_rough_cpu=$(cut -d' ' -f1 "$WORK/cc1.txt" | median)
cc_noop_cpu=$(cut -d' ' -f1 "$WORK/cc0.txt" | median)
cc_rough_wall=$(cut -d' ' -f2 "$WORK/cc1.txt" | median)
cc_noop_wall=$(cut -d' ' -f2 "$WORK/cc0.txt" | median)
cc_rough2_wall=$(cut -d' ' -f2 "$WORK/cc2.txt" | median)
n=$(wc -l < "$WORK/frame.asc")
# Full-frame seconds: each P2P_RESULT line ends "full frame: cpu A s wall B s".
full() { awk -v name="$1" -v col="$2" '$1 == "P2P_RESULT" && $2 == name {print $(NF - col)}' "$WORK/bench.txt"; }
org_cpu=$(full ours_organized_1t 4); org_wall=$(full ours_organized_1t 1)
unorg_cpu=$(full ours_unorganized_1t 4); unorg_wall=$(full ours_unorganized_1t 1)
org2_wall=$(full ours_organized_2t 1)
awk -v rc="$cc_rough_cpu" -v nc="$cc_noop_cpu" -v rw="$cc_rough_wall" -v nw="$cc_noop_wall" \
    -v r2w="$cc_rough2_wall" -v oc="$org_cpu" -v ow="$org_wall" -v uc="$unorg_cpu" \
    -v uw="$unorg_wall" -v o2w="$org2_wall" -v n="$n" 'BEGIN {
  cc = rc - nc; ccw = rw - nw
  printf "\nCloudCompare (%d points, 1 core): whole run cpu %.3f s, load+save only cpu %.3f s -> roughness cpu %.3f s (wall %.3f s)\n", n, rc, nc, cc, ccw
  printf "CloudCompare (all cores): roughness wall %.3f s (whole run minus 1-core load+save wall)\n", r2w - nw
  printf "P2P_RATIO cpu  cloudcompare_1core / ours_organized_1t   = %.1fx\n", cc / oc
  printf "P2P_RATIO cpu  cloudcompare_1core / ours_unorganized_1t = %.1fx\n", cc / uc
  printf "P2P_RATIO wall cloudcompare_1core / ours_organized_1t   = %.1fx\n", ccw / ow
  printf "P2P_RATIO wall cloudcompare_allcores / ours_organized_2t = %.1fx\n", (r2w - nw) / o2w
}'
echo "bench_p2p: raw numbers in $WORK"
