#!/usr/bin/env bash
# Sweeps every numeric flag of every command with hostile values (nan, inf, -inf, -1, 0, 1e300,
# and 100000 / 2147483647 for integers) and prints one line per run: exit status, seconds,
# the flag, the value and the first stderr line. A run that is not refused (exit 0 or an
# error that does not name the flag) is marked ACCEPTED, a crash (status > 128) CRASH, a run
# cut by the timeout HANG. Usage: scripts/flag_sweep.sh BUILD_DIR [COMMAND...]
# The inputs are throw-away: --bag/--labels/--gt/--input name a missing file, so that a value
# Check() accepts ends at "cannot open" instead of running the whole command.
set -uo pipefail
BIN="$(cd "${1:?usage: flag_sweep.sh BUILD_DIR [COMMAND...]}" && pwd)/apps/roughlabel"
shift
COMMANDS=("$@")
[ ${#COMMANDS[@]} -eq 0 ] && COMMANDS=(simulate label calibrate dataset evaluate roughness demo inspect)
TIMEOUT="${SWEEP_TIMEOUT_S:-20}"
WORK="$(mktemp -d /tmp/flag_sweep.XXXXXX)"
missing="$WORK/missing"

base_args() {
  case "$1" in
    simulate) echo "--out $WORK/out --duration_s 1 --rest_s 0.2 --camera_width 32 --camera_height 24 --camera_fx 25 --camera_fy 25 --world_margin_m 2" ;;
    label) echo "--bag $missing.bag --rig $missing.yaml --out $WORK/out" ;;
    calibrate) echo "--bag $missing.bag --rig $missing.yaml --out $WORK/out/c.yaml" ;;
    dataset) echo "--labels $missing --out $WORK/out" ;;
    evaluate) echo "--gt $missing --pred $missing" ;;
    roughness) echo "--input $missing.xyz --output $WORK/out.xyz" ;;
    demo) echo "--out $WORK/out --demo_quick --demo_duration_s 1" ;;
    inspect) echo "$missing.bag" ;;
  esac
}

for cmd in "${COMMANDS[@]}"; do
  # The command's own flags and the shared ones (apps/flags.cc), numeric only.
  "$BIN" "$cmd" --helpxml 2> /dev/null |
    grep -o '<flag><file>[^<]*</file><name>[^<]*</name>.*<type>[^<]*</type>' |
    sed -E 's#<flag><file>([^<]*)</file><name>([^<]*)</name>.*<type>([^<]*)</type>#\1 \2 \3#' |
    while read -r file flag type; do
      case "$file" in
        *apps/${cmd}_command.cc | *apps/flags.cc) ;;
        *apps/evaluate_command.cc) [ "$cmd" = dataset ] || continue ;;
        *) continue ;;
      esac
      case "$type" in
        double) values="nan inf -inf -1 0 1e300" ;;
        int32 | int64 | uint32 | uint64) values="-1 0 100000 2147483647" ;;
        *) continue ;;
      esac
      for v in $values; do
        rm -rf "$WORK/out" "$WORK/out.xyz"
        start=$(date +%s.%N)
        timeout -s KILL "$TIMEOUT" "$BIN" "$cmd" $(base_args "$cmd") "--$flag=$v" \
          > "$WORK/stdout" 2> "$WORK/stderr"
        rc=$?
        secs=$(echo "$(date +%s.%N) - $start" | bc)
        first=$(head -n 1 "$WORK/stderr" | cut -c1-160)
        verdict=ok
        if [ $rc -eq 137 ]; then verdict=HANG
        elif [ $rc -gt 128 ]; then verdict=CRASH
        elif [ $rc -eq 0 ] || ! grep -q -- "--$flag" <<< "$first"; then verdict=ACCEPTED
        fi
        printf '%-8s %3d %6.1fs %-10s --%s=%s | %s\n' "$verdict" "$rc" "$secs" "$cmd" "$flag" "$v" "$first"
      done
    done
done
rm -rf "$WORK"
