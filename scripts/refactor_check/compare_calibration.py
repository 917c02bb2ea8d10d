#!/usr/bin/env python3
"""compare_calibration.py REF_DIR NEW_DIR (two run_reference.sh outputs): max |difference| of every number in the calibrate outputs
(cal/C.yaml, cal/calibration_report.json without timings, cal/trajectory.csv,
cal/calibration_report_keyframes.csv). Prints the largest difference per file."""
import json, re, sys
ref, new = sys.argv[1], sys.argv[2]
NUM = re.compile(r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf')
def nums_text(path):
    with open(path) as f:
        txt = f.read()
    txt = re.sub(r'"[^"]*"', '""', txt)  # paths
    return [float(x) for x in NUM.findall(txt)]
def flat(j, out, key=''):
    if isinstance(j, dict):
        for k in sorted(j):
            if k.endswith('time_s'): continue
            flat(j[k], out, key + '.' + k)
    elif isinstance(j, list):
        for i, v in enumerate(j): flat(v, out, key + f'[{i}]')
    elif isinstance(j, bool) or isinstance(j, str) or j is None:
        out.append((key, j))
    else:
        out.append((key, float(j)))
worst = 0.0
for name in ['cal/C.yaml', 'cal/trajectory.csv', 'cal/calibration_report_keyframes.csv']:
    a, b = nums_text(f'{ref}/{name}'), nums_text(f'{new}/{name}')
    if len(a) != len(b):
        print(f'{name}: {len(a)} vs {len(b)} numbers'); worst = float('inf'); continue
    d = 0.0
    for x, y in zip(a, b):
        if x != x or y != y:
            if not (x != x and y != y): d = float('inf')
        else:
            d = max(d, abs(x - y))
    print(f'{name}: {len(a)} numbers, max |diff| {d:.3g}'); worst = max(worst, d)
a, b = [], []
flat(json.load(open(f'{ref}/cal/calibration_report.json')), a)
flat(json.load(open(f'{new}/cal/calibration_report.json')), b)
da = dict(a); db = dict(b); d = 0.0
for k in sorted(set(da) | set(db)):
    x, y = da.get(k, 'MISSING'), db.get(k, 'MISSING')
    if isinstance(x, float) and isinstance(y, float):
        if not (x != x and y != y): d = max(d, abs(x - y))
    elif k in ('.bag', '.out', '.rig', '.trajectory'):
        pass
    elif k == '.termination' and isinstance(x, str) and isinstance(y, str):
        if x.split(':')[0] != y.split(':')[0]: print(f'report {k}: {x!r} vs {y!r}'); d = float('inf')
    elif x != y:
        print(f'report {k}: {x!r} vs {y!r}'); d = float('inf')
print(f'cal/calibration_report.json: {len(a)} fields, max |diff| {d:.3g}'); worst = max(worst, d)
print(f'WORST {worst:.3g}')
sys.exit(0 if worst <= 1e-9 else 1)
