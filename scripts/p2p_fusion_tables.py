#!/usr/bin/env python3
"""Per-class and per-range tables of a scripts/p2p_fusion_experiment.sh run (issue 20).

    scripts/p2p_fusion_tables.py WORK_DIR

Reads WORK_DIR/labels/sim<seed>/<variant>.eval.json (`roughlabel evaluate --json_file`, p2p
inside the labels against the noise-free-depth truth) and prints, per seed and variant, the
class-average accuracy, mIoU, per-class IoU and recall (classes 0-3) and the mIoU per range
bin of the seen ground point (0-5, 5-10, 10-20 m), as Markdown rows.
"""
import glob
import json
import os
import sys

VARIANTS = ["per_frame_cal", "fused_cal", "fused_nominal", "fused_truth"]
NAMES = {"per_frame_cal": "per-frame, calibration", "fused_cal": "fused, calibration",
         "fused_nominal": "fused, nominal rig + dead reckoning",
         "fused_truth": "fused, true rig + trajectory (bound)"}


def fmt(values):
    return " / ".join("-" if v is None else "%.3f" % v for v in values)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    work = sys.argv[1]
    print("| seed | labels | class-avg acc | mIoU | IoU class 0 / 1 / 2 / 3 | "
          "recall class 0 / 1 / 2 / 3 | mIoU 0-5 / 5-10 / 10-20 m |")
    print("|---|---|---|---|---|---|---|")
    for sim in sorted(glob.glob(os.path.join(work, "labels", "sim*"))):
        seed = os.path.basename(sim)[3:]
        for variant in VARIANTS:
            path = os.path.join(sim, variant + ".eval.json")
            if not os.path.exists(path):
                continue
            e = json.load(open(path))
            bins = {b["range"]: b["mean_iou"] for b in e.get("range_bins", [])}
            print("| %s | %s | %.4f | %.4f | %s | %s | %s |" % (
                seed, NAMES[variant], e["class_avg_acc"], e["mean_iou"],
                fmt(e["per_class_iou"]), fmt(e["per_class_acc"]),
                fmt([bins.get(r) for r in ("0-5", "5-10", "10-20")])))


if __name__ == "__main__":
    main()
