"""Bad bags for the bad-input corpus (bad_inputs.py): damaged copies of the simulated session,
and small sessions written with Python's rosbag whose streams are hostile (NaN samples, stamp
jumps, clocks an hour apart, broken images). The unharmed crafted session is itself a fixture
that `label` must accept (checked by `make`), so each case fails for its own harm only."""
import math
import os
import shutil
import struct
import zlib

import rosbag
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, Imu

import corpus_files

T0 = 1600000000.0
WIDTH, HEIGHT = 160, 90


def texture(k):
    """An rgb8 image with a moving pattern (deterministic)."""
    row = bytearray()
    for y in range(HEIGHT):
        for x in range(WIDTH):
            v = ((x * 7 + y * 13 + k * 5) * 2654435761 >> 13) & 0xFF
            row += bytes((v, (v * 3) & 0xFF, (v * 7) & 0xFF))
    return bytes(row)


def write_session(path, harm=None, duration_s=6.0):
    """IMU at 200 Hz, odometry at 50 Hz (2 m/s after 0.5 s), rgb8 images at 10 Hz and a
    CameraInfo, on the topics of corpus_files.good_rig(). `harm(kind, index, msg)` may edit a
    message or return False to drop it."""
    harm = harm or (lambda kind, i, msg: True)
    with rosbag.Bag(path, "w") as bag:
        info = CameraInfo()
        info.header.stamp = rospy.Time.from_sec(T0)
        info.width, info.height = WIDTH, HEIGHT
        info.K = [600, 0, 79.5, 0, 600, 44.5, 0, 0, 1]
        info.P = [600, 0, 79.5, 0, 0, 600, 44.5, 0, 0, 0, 1, 0]
        info.D = [0, 0, 0, 0, 0]
        if harm("camera_info", 0, info) is not False:
            bag.write("/camera/left/camera_info", info, info.header.stamp)
        for i in range(int(duration_s * 200)):
            t = T0 + i / 200.0
            m = Imu()
            m.header.stamp = rospy.Time.from_sec(t)
            m.linear_acceleration.z = 9.81 + 0.3 * math.sin(i * 0.7)
            m.linear_acceleration.x = 0.05 * math.sin(i * 0.1)
            m.angular_velocity.z = 0.05
            if harm("imu", i, m) is not False:
                bag.write("/imu/data", m, m.header.stamp)
        for i in range(int(duration_s * 50)):
            t = T0 + i / 50.0
            o = Odometry()
            o.header.stamp = rospy.Time.from_sec(t)
            o.twist.twist.linear.x = 2.0 if t - T0 > 0.5 else 0.0
            o.twist.twist.angular.z = 0.05
            if harm("odom", i, o) is not False:
                bag.write("/odom", o, o.header.stamp)
        for k in range(int(duration_s * 10)):
            img = Image()
            img.header.stamp = rospy.Time.from_sec(T0 + k * 0.1)
            img.width, img.height, img.encoding, img.step = WIDTH, HEIGHT, "rgb8", WIDTH * 3
            img.data = texture(k)
            out = harm("image", k, img)
            if out is False:
                continue
            msg = out if out not in (True, None) else img
            bag.write("/camera/left/image_rect_color", msg, img.header.stamp)


def set_nan_accel(m):
    m.linear_acceleration.z = float("nan")


STREAM_HARMS = ("imu_", "gyro_", "odom_", "camera_hour")
# Harms `label` can only see once it has read the frames (their stamps): it leaves a resumable
# folder marked incomplete (docs/decisions.md, "Validate before writing").
SEEN_WHILE_LABELING = ("camera_hour_off", "camera_same_stamp")


def compressed(stamp, fmt, data):
    c = CompressedImage()
    c.header.stamp = stamp
    c.format = fmt
    c.data = data
    return c


def stream_harms():
    """(name, harm, what the reason must mention)."""
    def only(kind, fn):
        def harm(k, i, msg):
            return fn(i, msg) if k == kind else True
        return harm

    def drop(kind):
        return lambda k, i, msg: k != kind

    def nan_every(kind, every, setter):
        def fn(i, msg):
            if i % every == 0:
                setter(msg)
            return True
        return only(kind, fn)

    def shift(kind, seconds, start=0):
        def fn(i, msg):
            if i >= start:
                msg.header.stamp = rospy.Time.from_sec(msg.header.stamp.to_sec() + seconds)
            return True
        return only(kind, fn)

    def same_stamp(kind):
        def fn(i, msg):
            msg.header.stamp = rospy.Time.from_sec(T0 + 1.0)
            return True
        return only(kind, fn)

    def image_edit(edit):
        def fn(i, img):
            return edit(img)
        return only("image", fn)

    def bad_step(img):
        img.step = WIDTH * 3 + 17
        return True

    def short_data(img):
        img.data = img.data[: len(img.data) // 3]
        return True

    def bad_encoding(img):
        img.encoding = "weird16"
        return True

    def zero_size(img):
        img.width, img.height, img.step, img.data = 0, 0, 0, b""
        return True

    def huge_size(img):
        img.width, img.height, img.step = 100000, 100000, 300000
        return True

    png_bomb = corpus_files.png_bomb(16000, 16000)
    return [
        ("no_images", drop("image"), "image"),
        ("no_imu", drop("imu"), "imu"),
        ("no_odom", drop("odom"), "odom"),
        ("imu_all_nan", nan_every("imu", 1, set_nan_accel), "imu"),
        ("imu_half_nan", nan_every("imu", 2, set_nan_accel), "imu"),
        ("gyro_all_nan", nan_every("imu", 1, lambda m: setattr(m.angular_velocity, "z", float("inf"))),
         "imu"),
        ("odom_all_nan", nan_every("odom", 1, lambda o: setattr(o.twist.twist.linear, "x",
                                                                 float("nan"))), "odom"),
        ("imu_same_stamp", same_stamp("imu"), "imu"),
        ("imu_jump_3h", shift("imu", 3 * 3600.0, start=600), "imu"),
        ("odom_jump_3h", shift("odom", 3 * 3600.0, start=150), "odom"),
        ("camera_hour_off", shift("image", 3600.0), "camera"),
        ("camera_same_stamp", same_stamp("image"), "image"),
        ("image_bad_step", image_edit(bad_step), "image"),
        ("image_short_data", image_edit(short_data), "image"),
        ("image_bad_encoding", image_edit(bad_encoding), "weird16"),
        ("image_zero_size", image_edit(zero_size), "image"),
        ("image_huge_size", image_edit(huge_size), "image"),
        ("compressed_garbage", image_edit(lambda img: compressed(img.header.stamp, "png",
                                                                   b"\x89PNG garbage")), "image"),
        ("compressed_bomb", image_edit(lambda img: compressed(img.header.stamp, "png", png_bomb)),
         "image"),
    ]


def camera_info_harms():
    def edit(fn):
        def harm(k, i, msg):
            if k == "camera_info":
                fn(msg)
            return True
        return harm

    def set_k(index, value):
        """The entry of K and the same entry of P (the camera comes from P when it is valid)."""
        def fn(info):
            k, p = list(info.K), list(info.P)
            k[index] = value
            p[{0: 0, 2: 2, 4: 5, 5: 6}[index]] = value
            info.K, info.P = k, p
        return fn

    return [
        ("camera_info_nan_fx", edit(set_k(0, float("nan"))), "camera_info"),
        ("camera_info_zero_fx", edit(set_k(0, 0.0)), "camera_info"),
        ("camera_info_huge_fx", edit(set_k(0, 1e300)), "camera_info"),
        ("camera_info_inf_cx", edit(set_k(2, float("inf"))), "camera_info"),
        ("camera_info_zero_size", edit(lambda info: setattr(info, "width", 0)), "camera_info"),
        ("camera_info_missing", lambda k, i, msg: k != "camera_info", "camera_info"),
    ]


def damaged_copies(source, rng):
    data = open(source, "rb").read()
    out = [("empty", b""), ("random_bytes", bytes(rng.randrange(256) for _ in range(4096))),
           ("magic_only", b"#ROSBAG V2.0\n"), ("text", b"this is not a bag\n" * 20),
           ("v1_magic", b"#ROSRECORD V1.2\n" + data[13:2000])]
    for share in [0.01, 0.5, 0.99]:
        out.append((f"truncated_{int(share * 100)}", data[: int(len(data) * share)]))
    # The bag header record: 4-byte length, then its fields (the rest of 4096 is padding).
    header_end = 13 + 4 + struct.unpack("<I", data[13:17])[0]
    for k in range(4):
        flipped = bytearray(data)
        for _ in range(4):
            flipped[rng.randrange(17, header_end)] ^= 0xFF
        out.append((f"header_flips_{k}", bytes(flipped)))
    return out


def nominal_rig_without_intrinsics():
    rig = corpus_files.good_rig()
    rig["camera"] = {"width": WIDTH, "height": HEIGHT, "fx": 0, "fy": 0, "cx": 0, "cy": 0}
    return corpus_files.rig_text(rig)


def bag_cases(fix, inputs, rng):
    cases = []
    for command in ["label", "calibrate", "inspect"]:
        for name, data in damaged_copies(os.path.join(fix, "sim", "session.bag"), rng):
            folder = f"bag_{command}_{name}"
            corpus_files.write(inputs, folder, "bad.bag", data)
            if command == "inspect":
                args = ["inspect", "{IN}/bad.bag"]
            elif command == "label":
                args = corpus_files.label_args("{FIX}/sim/rig_nominal.yaml")
            else:
                args = ["calibrate", "--bag", "{IN}/bad.bag", "--rig", "{FIX}/sim/rig_nominal.yaml",
                        "--out", "{OUT}.yaml"]
            args = [a.replace("{FIX}/sim/session.bag", "{IN}/bad.bag") for a in args]
            cases.append({"id": f"bag/{command}/{name}", "in": folder, "expect": "bad.bag",
                          "args": args})
    # The crafted sessions: the good one is a fixture, each harmed one a case.
    good_rig = os.path.join(fix, "crafted_rig.yaml")
    with open(good_rig, "w") as f:
        f.write(corpus_files.rig_text(corpus_files.good_rig()))
    write_session(os.path.join(fix, "crafted.bag"))
    intrinsics_rig = os.path.join(fix, "crafted_rig_camera_info.yaml")
    with open(intrinsics_rig, "w") as f:
        f.write(nominal_rig_without_intrinsics())
    for harms, rig in [(stream_harms(), "{FIX}/crafted_rig.yaml"),
                       (camera_info_harms(), "{FIX}/crafted_rig_camera_info.yaml")]:
        for name, harm, expect in harms:
            folder = f"stream_{name}"
            os.makedirs(os.path.join(inputs, folder))
            write_session(os.path.join(inputs, folder, "bad.bag"), harm)
            # calibrate reads the streams (not the images) before anything else.
            commands = ["label", "calibrate"] if name.startswith(STREAM_HARMS) else ["label"]
            for command in commands:
                out = "{OUT}" if command == "label" else "{OUT}.yaml"
                case = {"id": f"stream/{command}/{name}", "in": folder, "expect": expect,
                        "args": [command, "--bag", "{IN}/bad.bag", "--rig", rig, "--out", out]}
                if command == "label" and name in SEEN_WHILE_LABELING:
                    case["may_leave_incomplete"] = True
                cases.append(case)
    os.makedirs(os.path.join(inputs, "bag_directory", "d.bag"))
    cases.append({"id": "bag/label/directory", "in": "bag_directory", "expect": "d.bag",
                  "args": ["label", "--bag", "{IN}/d.bag", "--rig", "{FIX}/sim/rig_nominal.yaml",
                           "--out", "{OUT}"]})
    return cases


def good_fixture_commands():
    """Commands on the unharmed fixtures that must succeed (so a case fails only for its harm)."""
    return [
        ["label", "--bag", "{FIX}/crafted.bag", "--rig", "{FIX}/crafted_rig.yaml",
         "--out", "{OUT}"],
        ["label", "--bag", "{FIX}/crafted.bag", "--rig", "{FIX}/crafted_rig_camera_info.yaml",
         "--out", "{OUT}_ci"],
    ]
