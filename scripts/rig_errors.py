#!/usr/bin/python3
"""Errors of a calibrated rig against the true one (e.g. a simulated session's truth/rig.yaml).

Usage: scripts/rig_errors.py TRUE_RIG.yaml CALIBRATED.yaml

Prints the rotation error (total, and about the robot axes as a left perturbation of
robot_from_cam, the convention of C.yaml's rotation_* sigmas), the camera position error in
the robot frame and the time-offset error. Standard library only.
"""
import math
import re
import sys


def load(path):
    text = open(path).read()
    m = re.search(r"cam_from_robot:\s*\[([^\]]*)\]", text)
    o = re.search(r"^time_offset_s:\s*([-+0-9.eE]+)", text, re.M)
    if not m or not o:
        sys.exit(f"{path}: no cam_from_robot or time_offset_s (is it a rig file?)")
    v = [float(x) for x in m.group(1).replace("\n", " ").split(",")]
    if len(v) != 16:
        sys.exit(f"{path}: cam_from_robot has {len(v)} numbers, expected 16")
    rot = [[v[4 * r + c] for c in range(3)] for r in range(3)]
    t = [v[4 * r + 3] for r in range(3)]
    return rot, t, float(o.group(1))


def transpose(a):
    return [[a[c][r] for c in range(3)] for r in range(3)]


def matmul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def camera_position(rot, t):  # -R^T t: the camera's position in the robot frame
    rt = transpose(rot)
    return [-sum(rt[r][k] * t[k] for k in range(3)) for r in range(3)]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rt, tt, ot = load(sys.argv[1])
    rc, tc, oc = load(sys.argv[2])
    # robot_from_cam rotations; E = R_c R_t^T (robot axes).
    e = matmul(transpose(rc), rt)
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (e[0][0] + e[1][1] + e[2][2] - 1) / 2))))
    w = [math.degrees(x) / 2 for x in (e[2][1] - e[1][2], e[0][2] - e[2][0], e[1][0] - e[0][1])]
    pt, pc = camera_position(rt, tt), camera_position(rc, tc)
    d = [100.0 * (a - b) for a, b in zip(pc, pt)]
    print(f"rotation {angle:.3f} deg (roll {w[0]:+.3f} pitch {w[1]:+.3f} yaw {w[2]:+.3f}); "
          f"camera x/y/z {d[0]:+.2f} {d[1]:+.2f} {d[2]:+.2f} cm; "
          f"time offset {1e3 * (oc - ot):+.2f} ms")


if __name__ == "__main__":
    main()
