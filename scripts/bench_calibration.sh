#!/usr/bin/env bash
# Calibration time on whole sessions (issue 19: < 60 s on 2 cores for a 60 s session): each
# session calibrated with the defaults and with the baseline, the all-in-one autodiff visual
# factors (--calib_shared_frame_carry=false, the same maths), interleaved so that machine load
# hits both (which of the two runs first alternates from session to session). Prints per session the total, front-end and solve times with the solver's
# Jacobian and linear-solver split, the ratio baseline / defaults, both runs' rig errors
# against truth/rig.yaml, and whether they gave the same calibration; then the medians.
#
#   scripts/bench_calibration.sh BUILD_DIR OUT_DIR SESSION_DIR...
#
# SESSION_DIR is what `roughlabel simulate --seed S --duration_s 60 --out SESSION_DIR` wrote
# (session.bag, rig_nominal.yaml, truth/rig.yaml). Extra calibrate flags: $CALIBRATE_FLAGS.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ $# -lt 3 ]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 1
fi
build=$1
out=$2
shift 2
mkdir -p "$out"
# Absolute paths: the runs happen in the repository root (flagfiles include each other by
# repository-relative paths).
out="$(realpath "$out")"
bin="$(realpath "$build")/apps/roughlabel"
[ -x "$bin" ] || { echo "bench_calibration: $bin not built" >&2; exit 1; }
echo "bench_calibration: load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
rows="$out/rows.tsv"
: > "$rows"
order=(defaults baseline)
for session in "$@"; do
  session="$(realpath "$session")"
  name="$(basename "$session")"
  # Which runs first alternates from session to session (page cache, machine load).
  for variant in "${order[@]}"; do
    dir="$out/$name/$variant"
    rm -rf "$dir"
    mkdir -p "$dir"
    extra=()
    [ "$variant" = baseline ] && extra=(--calib_shared_frame_carry=false)
    # Flagfiles include each other by repository-relative paths.
    (cd "$here/.." && "$bin" calibrate --flagfile=experiments/calibration/default.flags \
      --bag "$session/session.bag" --rig "$session/rig_nominal.yaml" --out "$dir/C.yaml" \
      --progress=false "${extra[@]}" ${CALIBRATE_FLAGS:-} > "$dir/calibrate.log" 2>&1) || {
      echo "bench_calibration: calibrate failed on $session ($variant), see $dir/calibrate.log" >&2
      exit 1
    }
    errors="$("$here/rig_errors.py" "$session/truth/rig.yaml" "$dir/C.yaml")"
    printf '%s\t%s\t%s\t%s\n' "$name" "$variant" "$dir/calibration_report.json" "$errors" >> "$rows"
  done
  order=("${order[1]}" "${order[0]}")
done
/usr/bin/python3 - "$rows" <<'PYEOF'
import json, statistics, sys
rows = [line.rstrip("\n").split("\t") for line in open(sys.argv[1])]
runs = {}
for name, variant, report, errors in rows:
    j = json.load(open(report))
    solves = j.get("solves", [])
    runs[(name, variant)] = {
        "total": j["total_time_s"], "front": j["front_end_time_s"], "solve": j["solve_time_s"],
        "jac": sum(s["jacobian_time_s"] for s in solves),
        "lin": sum(s["linear_solver_time_s"] for s in solves),
        "iters": j["iterations"], "errors": errors,
        "params": {p["name"]: p["value"] for p in j.get("parameters", [])},
    }
names = list(dict.fromkeys(n for n, _ in runs))
print("session | variant | total s | front end s | solve s (Jacobians / linear solver) | iterations")
ratios, totals = [], []
for n in names:
    for v in ("defaults", "baseline"):
        r = runs[(n, v)]
        print(f"{n} | {v} | {r['total']:.1f} | {r['front']:.1f} | {r['solve']:.1f} "
              f"({r['jac']:.1f} / {r['lin']:.1f}) | {r['iters']}")
    d, b = runs[(n, "defaults")], runs[(n, "baseline")]
    # The same maths summed in another order: equal to rounding, not to the last bit.
    keys_same = d["params"].keys() == b["params"].keys()
    diff = max((abs(d["params"][k] - b["params"][k]) for k in d["params"]), default=0.0) \
        if keys_same else float("inf")
    same = keys_same and diff <= 1e-6
    ratios.append(b["total"] / d["total"])
    totals.append(d["total"])
    print(f"{n}: baseline / defaults {ratios[-1]:.2f}x; defaults {d['errors']}; "
          f"baseline {b['errors']}; "
          f"largest parameter difference from the baseline {diff:.1e} "
          f"({'the same calibration' if same else 'THE CALIBRATION DIFFERS'})")
if not totals:
    sys.exit("bench_calibration: no session measured")
print(f"median total: defaults {statistics.median(totals):.1f} s (max {max(totals):.1f} s, "
      f"target < 60 s: {'met' if max(totals) < 60 else 'NOT met'}); "
      f"median ratio baseline / defaults {statistics.median(ratios):.2f}x")
PYEOF
