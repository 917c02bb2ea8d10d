#!/usr/bin/python3
"""The bad-input corpus (issue 15): hundreds of hostile inputs, each of which must make
`roughlabel` exit 1 with a one-line reason on the first stderr line, write nothing and leave
its inputs untouched.

  bad_inputs.py make BIN WORK      good fixtures (a short simulated session, its labels, a
                                   cloud) in WORK/fixtures, then the cases in WORK/cases.jsonl
  bad_inputs.py run BIN WORK K/N [PREFIX]
                                   runs the K-th of N shards of the cases (CTest runs N
                                   shards), or only the cases whose id starts with PREFIX
  bad_inputs.py list WORK          prints the case ids

A case is one command line with placeholders {FIX} (the fixtures), {IN} (the case's own input
folder, made by the generator) and {OUT} (an output path, maybe with an extension added; no
path starting with it may exist after the run, nor its temporary siblings), the
text the first stderr line must contain, and optionally a folder that must be unchanged. A
`label` case whose harm can only be seen while the frames are read (`may_leave_incomplete`)
may leave a resumable folder, but only one whose manifest says `"complete": false`.
The generator is deterministic (fixed seed, sorted flags), so every run tests the same cases.
"""
import hashlib
import json
import os
import random
import re
import shutil
import subprocess
import sys

import corpus_bags
import corpus_files

TIMEOUT_S = 60  # a case that runs longer counts as a hang


# --- flags ------------------------------------------------------------------------------------
# Valid arguments that let each command get as far as checking its options; the case's bad
# flag comes last (gflags keeps the last value).
BASE_ARGS = {
    "simulate": ["--out", "{OUT}", "--duration_s", "2", "--camera_width", "64",
                 "--camera_height", "36"],
    "calibrate": ["--bag", "{FIX}/sim/session.bag", "--rig", "{FIX}/sim/rig_nominal.yaml",
                  "--out", "{OUT}.yaml"],
    "label": ["--bag", "{FIX}/sim/session.bag", "--rig", "{FIX}/sim/rig_nominal.yaml",
              "--out", "{OUT}"],
    "dataset": ["--labels", "{FIX}/labels", "--out", "{OUT}"] + corpus_files.SMALL_DATASET,
    "roughness": ["--input", "{FIX}/cloud.xyz", "--output", "{OUT}.xyz"],
    "evaluate": ["--gt", "{FIX}/labels", "--pred", "{FIX}/labels", "--json_file", "{OUT}.json"],
    "demo": ["--out", "{OUT}"],
    "batch": ["--sessions", "{FIX}/sessions.yaml", "--calibrate=false", "--out", "{OUT}"]
    + corpus_files.SMALL_DATASET,
    "ablate": ["--simulate_seeds", "1", "--variants", "{FIX}/variants", "--out", "{OUT}"],
}

# Flags for which a value the sweep would try is legitimately valid (with the reason).
VALID_INT_VALUES = {
    "seed",  # any integer is a seed
}
# Enumerations: any other word must be refused naming the flag.
ENUM_FLAGS = {
    "calibrate": ["calib_loss"],
    "label": ["footprint", "imu_band_hz", "imu_classes", "imu_filter", "imu_speed_exponent",
              "overlay_format", "p2p_fusion", "p2p_mode", "p2p_neighbors", "path_clip", "sync",
              "time_offset_override_s", "yaw_rate_source"],
    "roughness": ["mode"],
    "simulate": ["camera_distortion", "camera_model", "depth_encoding", "image_encoding",
                 "truth_p2p_source"],
    "dataset": ["split_by"],
    "ablate": ["reference", "sweep_x", "variant_rig", "variant_trajectory"],
}


def command_flags(binary):
    """{command: [(flag, type)]} for the flags defined in apps/<command>_command.cc."""
    xml = subprocess.run([binary, "label", "--helpxml"], capture_output=True, text=True).stdout
    flags = {}
    pattern = (r"<flag><file>([^<]*)</file><name>([^<]*)</name><meaning>[^<]*</meaning>"
               r"<default>[^<]*</default><current>[^<]*</current><type>([^<]*)</type>")
    for path, name, kind in re.findall(pattern, xml):
        match = re.search(r"apps/(\w+)_command\.cc$", path)
        if match:
            flags.setdefault(match.group(1), []).append((name, kind))
    return {command: sorted(entries) for command, entries in sorted(flags.items())}


def flag_cases(binary):
    cases = []
    flags = command_flags(binary)
    for command, entries in flags.items():
        if command not in BASE_ARGS:
            continue
        for name, kind in entries:
            values = []
            if kind == "double":
                values = ["nan", "inf", "-inf"]
            elif kind == "int32" and name not in VALID_INT_VALUES:
                values = ["-1000000000"]
            elif kind == "string" and name in ENUM_FLAGS.get(command, []):
                values = ["no_such_choice"]
            for value in values:
                cases.append({
                    "id": f"flag/{command}/{name}={value}",
                    "args": [command] + BASE_ARGS[command] + [f"--{name}={value}"],
                    "expect": name,
                })
    # Shared flags, once per command that has them.
    for command in ["label", "calibrate", "simulate", "dataset", "roughness", "batch"]:
        cases.append({"id": f"flag/{command}/threads=-3",
                      "args": [command] + BASE_ARGS[command] + ["--threads=-3"],
                      "expect": "threads"})
    return cases


# --- the runner -------------------------------------------------------------------------------
def substitute(args, fix, case_in, out):
    return [a.replace("{FIX}", fix).replace("{IN}", case_in).replace("{OUT}", out) for a in args]


def tree_digest(path):
    """Names, sizes and contents of everything under `path` (to prove nothing changed)."""
    digest = hashlib.sha256()
    if not os.path.exists(path):
        return "absent"
    for root, dirs, files in os.walk(path):
        dirs.sort()
        for name in sorted(files):
            full = os.path.join(root, name)
            digest.update(os.path.relpath(full, path).encode())
            with open(full, "rb") as f:
                digest.update(hashlib.sha256(f.read()).digest())
        for name in dirs:
            digest.update(("dir:" + os.path.relpath(os.path.join(root, name), path)).encode())
    return digest.hexdigest()


def incomplete_label_folder(path):
    """A label folder whose manifest says the run did not finish (docs/decisions.md)."""
    try:
        with open(os.path.join(path, "manifest.json")) as f:
            return json.load(f).get("complete") is False
    except (OSError, ValueError):
        return False


def run_case(binary, work, case):
    """Returns None when the case behaved, else what went wrong."""
    fix = os.path.join(work, "fixtures")
    case_in = os.path.join(work, "inputs", case.get("in", "none"))
    run_dir = os.path.join(work, "runs", re.sub(r"[^\w.=-]+", "_", case["id"]))
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    out = os.path.join(run_dir, "out")
    unchanged = [substitute([p], fix, case_in, out)[0] for p in case.get("unchanged", [])]
    unchanged.append(case_in)
    before = {p: tree_digest(p) for p in unchanged}
    args = [binary] + substitute(case["args"], fix, case_in, out)
    try:
        proc = subprocess.run(args, capture_output=True, text=True, errors="replace",
                              timeout=TIMEOUT_S, cwd=run_dir)
    except subprocess.TimeoutExpired:
        return f"hang: no exit within {TIMEOUT_S} s"
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    first = lines[0] if lines else ""
    problems = []
    if proc.returncode != 1:
        problems.append(f"exit status {proc.returncode} (want 1)")
    if not first:
        problems.append("nothing on stderr")
    elif case["expect"].lower() not in first.lower():
        problems.append(f"first stderr line does not mention '{case['expect']}'")
    written = sorted(n for n in os.listdir(run_dir) if n.startswith("out"))
    if written == ["out"] and case.get("may_leave_incomplete") and incomplete_label_folder(out):
        written = []  # a failure found while reading the frames: resumable, marked incomplete
    if written:
        problems.append("wrote " + ", ".join(written))
    for path, digest in before.items():
        if tree_digest(path) != digest:
            problems.append("changed " + path)
    if not problems:
        shutil.rmtree(run_dir, ignore_errors=True)
        return None
    return "; ".join(problems) + f"\n    first stderr line: {first[:300]}"


def load_cases(work):
    with open(os.path.join(work, "cases.jsonl")) as f:
        return [json.loads(line) for line in f]


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    action = sys.argv[1]
    if action == "list":
        for case in load_cases(sys.argv[2]):
            print(case["id"])
        return 0
    binary, work = os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    if action == "make":
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        fix = os.path.join(work, "fixtures")
        inputs = os.path.join(work, "inputs")
        corpus_files.make_fixtures(binary, fix)
        rng = random.Random(15)
        cases = flag_cases(binary)
        cases += corpus_files.file_cases(fix, inputs, rng)
        cases += corpus_bags.bag_cases(fix, inputs, rng)
        controls = (corpus_files.good_fixture_commands(fix)
                    + corpus_bags.good_fixture_commands())
        for i, args in enumerate(controls):
            out = os.path.join(work, "controls", str(i))
            proc = subprocess.run([binary] + substitute(args, fix, "", out), capture_output=True,
                                  text=True)
            if proc.returncode != 0:
                raise SystemExit(f"control {args} failed (the unharmed input must be accepted):\n"
                                 + proc.stderr)
        shutil.rmtree(os.path.join(work, "controls"))
        ids = [c["id"] for c in cases]
        assert len(ids) == len(set(ids)), "duplicate case ids"
        with open(os.path.join(work, "cases.jsonl"), "w") as f:
            for case in cases:
                f.write(json.dumps(case, sort_keys=True) + "\n")
        print(f"{len(cases)} cases in {work}/cases.jsonl")
        return 0
    if action == "run":
        shard, shards = (int(x) for x in sys.argv[4].split("/"))
        cases = load_cases(work)
        mine = [c for i, c in enumerate(cases) if i % shards == shard]
        if len(sys.argv) > 5:  # an id prefix, to rerun one family by hand
            mine = [c for c in mine if c["id"].startswith(sys.argv[5])]
        fixture_digest = tree_digest(os.path.join(work, "fixtures"))
        failures = []
        for case in mine:
            problem = run_case(binary, work, case)
            if problem:
                failures.append(f"{case['id']}: {problem}")
        if tree_digest(os.path.join(work, "fixtures")) != fixture_digest:
            failures.append("the fixtures changed (a command wrote into its input)")
        for failure in failures:
            print("FAIL " + failure)
        print(f"shard {shard}/{shards}: {len(mine) - len(failures)} of {len(mine)} cases behaved")
        return 1 if failures else 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
