#!/usr/bin/python3
"""Label agreement from an `roughlabel evaluate --num_classes 5 --json_file F` confusion.

Classes 0-3 are the IMU roughness classes, 4 is "no information". The agreement is the
share of pixels with the same class among the pixels that either label set labeled (both
"no information" is left out): the measure of issue 7.
Usage: label_agreement.py EVAL.json
"""
import json
import sys

c = json.load(open(sys.argv[1]))["confusion"]
n = len(c)
none = n - 1
either = sum(c[i][j] for i in range(n) for j in range(n)) - c[none][none]
same = sum(c[i][i] for i in range(none))
print(f"{100.0 * same / either:.2f}" if either else "nan")
