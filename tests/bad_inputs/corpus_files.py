"""Bad rigs, Kalibr files, point clouds, label folders, trajectories and calibrations for the
bad-input corpus (bad_inputs.py). Each case writes its inputs into inputs/<name>/."""
import json
import os
import shutil
import struct
import subprocess
import zlib


def run(binary, args):
    proc = subprocess.run([binary] + args, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"fixture command failed: roughlabel {' '.join(args)}\n{proc.stderr}")


# Crop and patch sizes that fit the fixtures' 160x90 images (the defaults are for 1024x544).
SMALL_DATASET = ["--subimage_width", "120", "--subimage_height", "60", "--patch_size", "16",
                 "--patch_stride", "8", "--patch_region_width", "60", "--patch_region_height",
                 "20", "--patch_bottom_margin", "8", "--resize_width", "80",
                 "--resize_height", "45"]


def make_fixtures(binary, fix):
    """A good 8 s session, its labels, a good cloud, a good rig in our and Kalibr's form."""
    os.makedirs(fix)
    run(binary, ["simulate", "--out", f"{fix}/sim", "--duration_s", "8", "--rest_s", "0.5",
                 "--camera_width", "160", "--camera_height", "90"])
    run(binary, ["label", "--bag", f"{fix}/sim/session.bag", "--rig", f"{fix}/sim/rig_nominal.yaml",
                 "--out", f"{fix}/labels"])
    os.makedirs(f"{fix}/variants")
    with open(f"{fix}/variants/nominal.flags", "w") as f:
        f.write("--calibrate=false\n")
    with open(f"{fix}/cloud.xyz", "w") as f:
        for i in range(20):
            for j in range(20):
                f.write(f"{i * 0.05:.3f} {j * 0.05:.3f} {((i * 7 + j * 3) % 5) * 0.002:.4f}\n")


# --- rigs -------------------------------------------------------------------------------------
class Raw(str):
    """A YAML token written as is (`.nan`, `[1, {a: 2}]`)."""


def yaml_value(value):
    if isinstance(value, Raw):
        return str(value)
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {yaml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(yaml_value(v) for v in value) + "]"
    return json.dumps(value)


def rig_text(rig, extra=""):
    return "".join(f"{key}: {yaml_value(value)}\n" for key, value in rig.items()) + extra


IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
# Camera at the robot origin looking forward (z_cam = x_robot), pitched 20 deg down, so the
# path 2 m below (path_height_m) is in view 4-7 m ahead.
CAM_FROM_ROBOT = [0, -1, 0, 0,
                  -0.3420201433256687, 0, -0.9396926207859084, 0,
                  0.9396926207859084, 0, -0.3420201433256687, 0,
                  0, 0, 0, 1]


def good_rig():
    return {
        "topics": {"imu": "/imu/data", "odom": "/odom", "image": "/camera/left/image_rect_color",
                   "depth": "/camera/depth", "camera_info": "/camera/left/camera_info"},
        "camera": {"width": 160, "height": 90, "fx": 600, "fy": 600, "cx": 79.5, "cy": 44.5},
        "imu_from_robot": list(IDENTITY),
        "cam_from_robot": list(CAM_FROM_ROBOT),
        "path_height_m": 2,
        "gravity_mps2": 9.81,
        "time_offset_s": 0,
        "sigmas": {"rotation_rad": 0.03, "translation_m": 0.05, "time_offset_s": 0.05},
    }


def rig_variants():
    """(name, yaml text, what the reason must mention)."""
    out = [("empty", "", "rig"), ("syntax", "topics: {imu: [unclosed\n", "rig"),
           ("list", "[1, 2, 3]\n", "rig"), ("scalar", "hello\n", "rig"),
           ("binary", "\x00\x01\x02\xff\xfe garbage \x00\n", "rig")]
    for key in ["topics", "camera", "imu_from_robot", "cam_from_robot", "path_height_m",
                "gravity_mps2"]:
        rig = good_rig()
        del rig[key]
        out.append((f"missing_{key}", rig_text(rig), key))
    out.append(("unknown_key", rig_text(good_rig(), "colour: red\n"), "colour"))
    out.append(("duplicate_key", rig_text(good_rig(), "path_height_m: 3\n"), "path_height_m"))
    bad_scalars = [".nan", ".inf", "-.inf", "nan", "abc", "[1]", "{a: 1}", "''"]
    for key, extra_bad in [("path_height_m", ["-1"]), ("gravity_mps2", ["0", "-9.81", "1e300"]),
                           ("time_offset_s", ["1e9", "-1e9"]),
                           ("vehicle_width_m", ["0", "-1.4", "1e300"])]:
        for i, token in enumerate(bad_scalars + extra_bad):
            rig = good_rig()
            rig[key] = Raw(token)
            out.append((f"{key}_{i}", rig_text(rig), key))
    for field, tokens in [("fx", ["0", "-600", ".nan", "1e300", "abc"]), ("fy", ["0", ".inf"]),
                          ("cx", [".nan", ".inf", "1e300"]), ("cy", [".nan", "-1e300"]),
                          ("width", ["-160", "0", "100000000", "abc"]), ("height", ["-90", "0"])]:
        for i, token in enumerate(tokens):
            rig = good_rig()
            rig["camera"][field] = Raw(token)
            out.append((f"camera_{field}_{i}", rig_text(rig), field))
    for field in ["rotation_rad", "translation_m", "time_offset_s"]:
        for i, token in enumerate([".nan", "-1", "0", ".inf"]):
            rig = good_rig()
            rig["sigmas"][field] = Raw(token)
            out.append((f"sigma_{field}_{i}", rig_text(rig), field))
    for key in ["cam_from_robot", "imu_from_robot"]:
        variants = {
            "nan": lambda m: [Raw(".nan")] + m[1:],
            "inf_translation": lambda m: m[:3] + [Raw(".inf")] + m[4:],
            "scaled": lambda m: [v * 2 if i < 11 and i % 4 != 3 else v for i, v in enumerate(m)],
            "short": lambda m: m[:15],
            "last_row": lambda m: m[:15] + [2],
            "strings": lambda m: ["a"] * 16,
        }
        for name, mutate in variants.items():
            rig = good_rig()
            rig[key] = mutate(list(rig[key]))
            out.append((f"{key}_{name}", rig_text(rig), key))
        rig = good_rig()
        rig[key] = {"a": 1}
        out.append((f"{key}_map", rig_text(rig), key))
    for topic in ["imu", "image"]:
        for i, token in enumerate(["[a, b]", "{x: 1}", "''"]):
            rig = good_rig()
            rig["topics"][topic] = Raw(token)
            out.append((f"topic_{topic}_{i}", rig_text(rig), topic))
    rig = good_rig()
    rig["topics"] = 5
    out.append(("topics_scalar", rig_text(rig), "topics"))
    return out


def kalibr_text(rostopic="/camera/left/image_rect_color", timeshift="0.0", t_cam_imu=None,
                intrinsics="[600, 600, 79.5, 44.5]", resolution="[160, 90]"):
    rows = t_cam_imu or [CAM_FROM_ROBOT[i:i + 4] for i in range(0, 16, 4)]
    matrix = "\n".join(f"  - {yaml_value(r) if not isinstance(r, Raw) else r}" for r in rows)
    return (f"cam0:\n  T_cam_imu:\n{matrix.replace('  - ', '  - ')}\n"
            f"  camera_model: pinhole\n  intrinsics: {intrinsics}\n"
            f"  distortion_model: radtan\n  distortion_coeffs: [0, 0, 0, 0]\n"
            f"  resolution: {resolution}\n  rostopic: {rostopic}\n"
            f"  timeshift_cam_imu: {timeshift}\n")


def kalibr_variants():
    rows = [CAM_FROM_ROBOT[i:i + 4] for i in range(0, 16, 4)]
    return [
        ("rostopic_map", kalibr_text(rostopic="{a: 1}"), "rostopic"),
        ("rostopic_list", kalibr_text(rostopic="[a, b]"), "rostopic"),
        ("timeshift_nan", kalibr_text(timeshift=".nan"), "timeshift_cam_imu"),
        ("timeshift_inf", kalibr_text(timeshift=".inf"), "timeshift_cam_imu"),
        ("timeshift_text", kalibr_text(timeshift="soon"), "timeshift_cam_imu"),
        ("intrinsics_3", kalibr_text(intrinsics="[600, 600, 79.5]"), "intrinsics"),
        ("intrinsics_nan", kalibr_text(intrinsics="[.nan, 600, 79.5, 44.5]"), "intrinsics"),
        ("intrinsics_negative", kalibr_text(intrinsics="[-600, 600, 79.5, 44.5]"), "intrinsics"),
        ("resolution_negative", kalibr_text(resolution="[-160, 90]"), "resolution"),
        ("resolution_map", kalibr_text(resolution="{w: 160}"), "resolution"),
        ("t_cam_imu_3_rows", kalibr_text(t_cam_imu=rows[:3]), "T_cam_imu"),
        ("t_cam_imu_nan", kalibr_text(t_cam_imu=[[Raw(".nan")] + rows[0][1:]] + rows[1:]),
         "T_cam_imu"),
        ("t_cam_imu_scalar", "cam0:\n  T_cam_imu: 5\n", "T_cam_imu"),
        ("cam0_list", "cam0: [1, 2]\n", "cam0"),
    ]


def label_args(rig_path):
    return ["label", "--bag", "{FIX}/sim/session.bag", "--rig", rig_path, "--out", "{OUT}"]


def sessions_text(fix, body):
    return f"rig: {fix}/sim/rig_nominal.yaml\nsessions:\n" + body


def batch_args(sessions_path):
    return (["batch", "--sessions", sessions_path, "--calibrate=false", "--out", "{OUT}"]
            + SMALL_DATASET)


def session_list_cases(fix, inputs):
    """`batch`'s sessions.yaml: refused, naming the key or the session, before anything is
    written (the bags are not opened: a missing bag is one failed session, not a refusal)."""
    bag = f"{fix}/sim/session.bag"
    variants = [
        ("unknown_key", f"  - {{name: a, bag: {bag}, bgg: x}}\n", "bgg"),
        ("missing_bag", "  - {name: a}\n", "bag"),
        ("duplicate_name", f"  - {{name: a, bag: {bag}}}\n  - {{name: A, bag: {bag}}}\n", "A"),
        ("unsafe_name", f"  - {{name: ../up, bag: {bag}}}\n", "../up"),
        ("reserved_name", f"  - {{name: dataset, bag: {bag}}}\n", "dataset"),
        ("calibrate_text", f"  - {{name: a, bag: {bag}, calibrate: maybe}}\n", "calibrate"),
        ("skip_list", f"  - {{name: a, bag: {bag}, skip: [x]}}\n", "skip"),
        ("no_sessions", "", "sessions"),
    ]
    cases = []
    for name, body, expect in variants:
        folder = f"sessions_{name}"
        write(inputs, folder, "sessions.yaml", sessions_text(fix, body))
        cases.append({"id": f"sessions/{name}", "in": folder, "expect": expect,
                      "args": batch_args("{IN}/sessions.yaml")})
    write(inputs, "sessions_not_yaml", "sessions.yaml", "sessions: [\n  {name: a\n")
    cases.append({"id": "sessions/not_yaml", "in": "sessions_not_yaml", "expect": "sessions.yaml",
                  "args": batch_args("{IN}/sessions.yaml")})
    cases.append({"id": "sessions/missing_file", "expect": "nope.yaml",
                  "args": batch_args("{FIX}/nope.yaml")})
    cases.append({"id": "sessions/bags_no_match", "expect": "--bags",
                  "args": ["batch", "--bags", "{FIX}/none_*.bag", "--rig",
                           "{FIX}/sim/rig_nominal.yaml", "--out", "{OUT}"]})
    for shard in ["2/2", "x", "-1/2", "0/0"]:
        cases.append({"id": f"sessions/shard_{shard.replace('/', '_of_')}", "expect": "--shard",
                      "args": batch_args("{FIX}/sessions.yaml") + [f"--shard={shard}"]})
    return cases


def rig_cases(inputs):
    cases = []
    for name, text, expect in rig_variants():
        folder = f"rig_{name}"
        write(inputs, folder, "rig.yaml", text)
        cases.append({"id": f"rig/{name}", "in": folder, "expect": expect,
                      "args": label_args("{IN}/rig.yaml")})
    for name, text, expect in kalibr_variants():
        folder = f"kalibr_{name}"
        write(inputs, folder, "camchain-imucam.yaml", text)
        cases.append({"id": f"kalibr/{name}", "in": folder, "expect": expect,
                      "args": label_args("{IN}/camchain-imucam.yaml")})
    # The same reader behind the other commands that take a rig.
    write(inputs, "rig_for_calibrate", "rig.yaml", rig_text(good_rig(), "gravity_mps2: .inf\n"))
    cases.append({"id": "rig/calibrate_duplicate_gravity", "in": "rig_for_calibrate",
                  "expect": "gravity_mps2",
                  "args": ["calibrate", "--bag", "{FIX}/sim/session.bag", "--rig", "{IN}/rig.yaml",
                           "--out", "{OUT}.yaml"]})
    cases.append({"id": "rig/missing_file", "expect": "nope.yaml",
                  "args": label_args("{FIX}/nope.yaml")})
    cases.append({"id": "rig/directory", "expect": "sim",
                  "args": label_args("{FIX}/sim")})
    return cases


# --- clouds -----------------------------------------------------------------------------------
def pcd_header(points, fields="x y z", data="ascii"):
    n = len(fields.split())
    return (f"# .PCD v0.7\nVERSION 0.7\nFIELDS {fields}\nSIZE {' '.join(['4'] * n)}\n"
            f"TYPE {' '.join(['F'] * n)}\nCOUNT {' '.join(['1'] * n)}\nWIDTH {points}\nHEIGHT 1\n"
            f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n")


def ply_header(vertices, fmt="ascii", props="xyz"):
    lines = "".join(f"property float {p}\n" for p in props)
    return f"ply\nformat {fmt} 1.0\nelement vertex {vertices}\n{lines}end_header\n"


def cloud_variants():
    """(name, file name, bytes, what the reason must mention)."""
    three = "0 0 0\n1 0 0\n0 1 0\n"
    return [
        ("xyz_empty", "c.xyz", b"", "c.xyz"),
        ("xyz_comments", "c.xyz", b"# nothing\n// here\n\n", "c.xyz"),
        ("xyz_two_columns", "c.xyz", b"1 2\n3 4\n", "c.xyz"),
        ("xyz_word", "c.xyz", b"1 2 3\n1 2 abc\n", "c.xyz"),
        ("xyz_nan", "c.xyz", b"1 2 3\nnan 0 0\n4 5 6\n", "c.xyz"),
        ("xyz_inf", "c.xyz", b"1 2 3\n0 inf 0\n", "c.xyz"),
        ("xyz_binary", "c.xyz", bytes(range(256)) * 4, "c.xyz"),
        ("pcd_billions", "c.pcd", (pcd_header(2000000000, data="binary")).encode() + b"\0" * 64,
         "c.pcd"),
        ("pcd_billions_ascii", "c.pcd", (pcd_header(2000000000) + three).encode(), "c.pcd"),
        ("pcd_truncated_binary", "c.pcd", pcd_header(1000, data="binary").encode() + b"\0" * 100,
         "c.pcd"),
        ("pcd_no_x", "c.pcd", (pcd_header(3, fields="a b c") + three).encode(), "c.pcd"),
        ("pcd_garbage_header", "c.pcd", b"VERSION banana\nFIELDS\nPOINTS -5\nDATA ascii\n", "c.pcd"),
        ("pcd_compressed_garbage", "c.pcd",
         pcd_header(100, data="binary_compressed").encode() + struct.pack("<II", 4000000000, 10)
         + b"\1" * 10, "c.pcd"),
        ("pcd_empty", "c.pcd", b"", "c.pcd"),
        ("ply_billions", "c.ply", (ply_header(2000000000) + three).encode(), "c.ply"),
        ("ply_billions_binary", "c.ply", ply_header(2000000000, "binary_little_endian").encode()
         + b"\0" * 36, "c.ply"),
        ("ply_no_end_header", "c.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n", "c.ply"),
        ("ply_no_x", "c.ply", (ply_header(3, props="abc") + three).encode(), "c.ply"),
        ("ply_empty", "c.ply", b"", "c.ply"),
        ("unknown_extension", "c.foo", three.encode(), "c.foo"),
    ]


def cloud_cases(inputs):
    cases = []
    for name, filename, data, expect in cloud_variants():
        folder = f"cloud_{name}"
        write(inputs, folder, filename, data)
        cases.append({"id": f"cloud/{name}", "in": folder, "expect": expect,
                      "args": ["roughness", "--input", "{IN}/" + filename,
                               "--output", "{OUT}.xyz"]})
    os.makedirs(os.path.join(inputs, "cloud_directory", "d.xyz"))
    cases.append({"id": "cloud/directory", "in": "cloud_directory", "expect": "d.xyz",
                  "args": ["roughness", "--input", "{IN}/d.xyz", "--output", "{OUT}.xyz"]})
    cases.append({"id": "cloud/missing", "expect": "none.xyz",
                  "args": ["roughness", "--input", "{FIX}/none.xyz", "--output", "{OUT}.xyz"]})
    write(inputs, "cloud_same", "c.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n")
    cases.append({"id": "cloud/output_is_input", "in": "cloud_same", "expect": "c.xyz",
                  "args": ["roughness", "--input", "{IN}/c.xyz", "--output", "{IN}/c.xyz"]})
    cases.append({"id": "cloud/output_extension", "expect": "out.foo",
                  "args": ["roughness", "--input", "{FIX}/cloud.xyz", "--output",
                           "{OUT}.foo"]})
    return cases


# --- label folders ----------------------------------------------------------------------------
def png_bomb(width, height):
    """A valid PNG header declaring width x height, with a tiny (truncated) image stream."""
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(b"\0" * 65536, 9)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def first_label_png(folder):
    names = sorted(os.listdir(os.path.join(folder, "labels_imu")))
    return names[len(names) // 2]


def label_folder_variants(fix):
    # A folder without frames.csv is valid for `dataset` (a row per label file, no speed).
    frames = open(os.path.join(fix, "labels", "frames.csv")).read().splitlines()
    header, rows = frames[0], frames[1:]
    columns = header.split(",")
    png = first_label_png(os.path.join(fix, "labels"))

    def without_column(name):
        i = columns.index(name)
        return "\n".join(",".join(c for j, c in enumerate(line.split(",")) if j != i)
                         for line in frames) + "\n"

    def replace_cell(name, value):
        i = columns.index(name)
        out = [header]
        for k, line in enumerate(rows):
            cells = line.split(",")
            if k == len(rows) // 2:
                cells[i] = value
            out.append(",".join(cells))
        return "\n".join(out) + "\n"

    return [
        ("frames_empty", {"frames.csv": b""}, "frames.csv"),
        ("frames_no_index", {"frames.csv": without_column("index").encode()}, "index"),
        ("frames_no_speed", {"frames.csv": without_column("mean_speed_mps").encode()},
         "mean_speed_mps"),
        ("frames_bad_index", {"frames.csv": replace_cell("index", "abc").encode()}, "frames.csv"),
        ("frames_binary", {"frames.csv": bytes(range(256))}, "frames.csv"),
        ("label_png_missing", {f"labels_imu/{png}": None}, png),
        ("label_png_garbage", {f"labels_imu/{png}": b"not a png at all"}, png),
        ("label_png_bomb", {f"labels_imu/{png}": png_bomb(16000, 16000)}, png),
        ("labels_dir_missing", {"labels_imu": None}, "labels_imu"),
    ]


def label_folder_cases(fix, inputs):
    cases = []
    for name, edits, expect in label_folder_variants(fix):
        folder = f"labels_{name}"
        target = os.path.join(inputs, folder, "labels")
        shutil.copytree(os.path.join(fix, "labels"), target)
        for rel, data in edits.items():
            path = os.path.join(target, rel)
            if data is None:
                shutil.rmtree(path) if os.path.isdir(path) else os.remove(path)
            else:
                with open(path, "wb") as f:
                    f.write(data)
        cases.append({"id": f"labels/dataset_{name}", "in": folder, "expect": expect,
                      "args": ["dataset", "--labels", "{IN}/labels", "--out", "{OUT}"] + SMALL_DATASET})
        if not name.startswith("frames"):
            cases.append({"id": f"labels/evaluate_{name}", "in": folder, "expect": expect,
                          "args": ["evaluate", "--gt", "{IN}/labels", "--pred", "{FIX}/labels",
                                   "--json_file", "{OUT}.json"]})
    cases.append({"id": "labels/dataset_out_is_labels", "expect": "labels",
                  "unchanged": ["{FIX}/labels"],
                  "args": ["dataset", "--labels", "{FIX}/labels", "--out", "{FIX}/labels"]
                  + SMALL_DATASET})
    cases.append({"id": "labels/dataset_missing", "expect": "nowhere",
                  "args": ["dataset", "--labels", "{FIX}/nowhere", "--out", "{OUT}"] + SMALL_DATASET})
    return cases


# --- trajectories and calibrations fed to label -----------------------------------------------
def trajectory_cases(fix, inputs):
    good = open(os.path.join(fix, "sim", "truth", "trajectory.csv")).read().splitlines()
    mid = len(good) // 2
    variants = [
        ("empty", ""),
        ("header_only", good[0] + "\n"),
        ("no_theta", "\n".join(",".join(l.split(",")[:3]) for l in good) + "\n"),
        ("nan_x", "\n".join(good[:mid] + ["1500000004,nan,0,0"] + good[mid + 1:]) + "\n"),
        ("inf_theta", "\n".join(good[:mid] + ["1500000004,1,0,inf"] + good[mid + 1:]) + "\n"),
        ("word", "\n".join(good[:mid] + ["1500000004,one,0,0"] + good[mid + 1:]) + "\n"),
        ("backwards", "\n".join([good[0]] + good[1:][::-1]) + "\n"),
        ("binary", "\x00\x01\x02garbage\xff\n"),
    ]
    cases = []
    for name, text in variants:
        folder = f"trajectory_{name}"
        write(inputs, folder, "traj.csv", text)
        cases.append({"id": f"trajectory/{name}", "in": folder, "expect": "traj.csv",
                      "args": label_args("{FIX}/sim/rig_nominal.yaml")
                      + ["--trajectory", "{IN}/traj.csv"]})
    calibrations = [
        ("offset_nan", rig_text({**good_rig(), "time_offset_s": Raw(".nan")}), "time_offset_s"),
        ("offset_huge", rig_text({**good_rig(), "time_offset_s": Raw("3600")}), "time_offset_s"),
        ("rotation_nan", rig_text({**good_rig(), "cam_from_robot": [Raw(".nan")] + CAM_FROM_ROBOT[1:]}),
         "cam_from_robot"),
        ("empty", "", "C.yaml"),
    ]
    for name, text, expect in calibrations:
        folder = f"calibration_{name}"
        write(inputs, folder, "C.yaml", text)
        cases.append({"id": f"calibration/{name}", "in": folder, "expect": expect,
                      "args": label_args("{FIX}/sim/rig_nominal.yaml")
                      + ["--calibration", "{IN}/C.yaml"]})
    for value in ["nan", "inf", "1e9"]:
        cases.append({"id": f"flag/label/time_offset_override_s={value}", "expect":
                      "time_offset_override_s", "args": label_args("{FIX}/sim/rig_nominal.yaml")
                      + [f"--time_offset_override_s={value}"]})
    return cases


def write(inputs, folder, name, data):
    path = os.path.join(inputs, folder, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)


def good_fixture_commands(fix):
    """Unharmed versions of the rig and Kalibr inputs, which `label` must accept."""
    with open(os.path.join(fix, "good_rig.yaml"), "w") as f:
        f.write(rig_text(good_rig()))
    with open(os.path.join(fix, "good_camchain-imucam.yaml"), "w") as f:
        f.write(kalibr_text())
    with open(os.path.join(fix, "sessions.yaml"), "w") as f:
        f.write(sessions_text(fix, "  - {name: a, bag: sim/session.bag}\n"))
    return [label_args("{FIX}/good_rig.yaml"), label_args("{FIX}/good_camchain-imucam.yaml"),
            batch_args("{FIX}/sessions.yaml"),
            ["dataset", "--labels", "{FIX}/labels", "--out", "{OUT}"] + SMALL_DATASET,
            ["evaluate", "--gt", "{FIX}/labels", "--pred", "{FIX}/labels",
             "--json_file", "{OUT}.json"],
            ["roughness", "--input", "{FIX}/cloud.xyz", "--output", "{OUT}.xyz"]]


def file_cases(fix, inputs, rng):
    del rng  # the file cases are fixed; bags use the seeded generator
    return (rig_cases(inputs) + cloud_cases(inputs) + label_folder_cases(fix, inputs)
            + trajectory_cases(fix, inputs) + session_list_cases(fix, inputs))
