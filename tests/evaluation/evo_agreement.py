#!/usr/bin/python3
"""ctest driver: runs `viomc eval --json` and evo_reference.py on generated TUM files and
asserts that every number agrees to 1e-6 relative (counts exactly).

The files (fixed numpy seed): a 200 Hz ground truth with 3-D motion and rotation, and
estimates at other rates (25 Hz shifted 3 ms, 30 Hz with jittered stamps, 200 Hz with a gap)
carrying position and rotation noise, a slow drift, and a rigid + scale misalignment.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

REL_TOL = 1e-6
# Absolute floor for values that are zero in exact arithmetic (e.g. a scale-free error of a
# perfect copy): double rounding of O(10 m) coordinates leaves ~1e-14.
ABS_FLOOR = 1e-12


def rotvec_to_quat(v):
    angle = np.linalg.norm(v)
    if angle < 1e-15:
        return np.array([0.0, 0.0, 0.0, 1.0])
    axis = v / angle
    return np.concatenate([axis * math.sin(angle / 2), [math.cos(angle / 2)]])


def rotvec_to_matrix(v):
    x, y, z, w = rotvec_to_quat(v)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(r):
    w = math.sqrt(max(0.0, 1 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


def truth_at(t):
    position = np.array([6 * math.sin(0.21 * t), 3 * math.sin(0.37 * t + 0.4),
                         1.5 * math.cos(0.13 * t) + 0.05 * t])
    rotvec = np.array([0.3 * math.sin(0.5 * t), 0.2 * math.cos(0.31 * t), 0.45 * t])
    return position, rotvec_to_matrix(rotvec)


def write_tum(path, rows):
    with open(path, "w") as f:
        f.write("# t tx ty tz qx qy qz qw\n")
        for t, p, r in rows:
            q = matrix_to_quat(r)
            f.write(" ".join(repr(float(v)) for v in [t, *p, *q]) + "\n")


def make_files(workdir):
    rng = np.random.default_rng(20240607)
    duration = 40.0
    gt = [(k / 200.0, *truth_at(k / 200.0)) for k in range(int(duration * 200))]
    write_tum(os.path.join(workdir, "gt.tum"), gt)

    def estimate(stamps, sigma_p, sigma_r_deg, drift, misalign, scale):
        r_m, t_m = misalign
        rows = []
        for t in stamps:
            p, r = truth_at(t)
            p = p + sigma_p * rng.standard_normal(3) + drift * t * np.array([1.0, -0.5, 0.2])
            r = r @ rotvec_to_matrix(math.radians(sigma_r_deg) * rng.standard_normal(3))
            rows.append((t, scale * (r_m @ p) + t_m, r_m @ r))
        return rows

    ident = (np.eye(3), np.zeros(3))
    moved = (rotvec_to_matrix(np.array([0.05, -0.08, 1.2])), np.array([2.0, -1.0, 0.5]))
    files = {}
    # 25 Hz, 3 ms late, noise, misaligned and scaled.
    stamps = [k / 25.0 + 0.003 for k in range(int(duration * 25))]
    files["misaligned_25hz"] = estimate(stamps, 0.03, 0.3, 0.0, moved, 1.07)
    # 30 Hz with +-2 ms jitter (not a divisor of 200 Hz), noise and drift, not misaligned.
    stamps = [k / 30.0 + 0.002 * rng.uniform(-1, 1) for k in range(int(duration * 30))]
    files["drift_30hz"] = estimate(sorted(stamps), 0.01, 0.2, 0.004, ident, 1.0)
    # 200 Hz with a 2 s gap, small noise, misaligned.
    stamps = [k / 200.0 for k in range(int(duration * 200)) if not 10.0 <= k / 200.0 < 12.0]
    files["gap_200hz"] = estimate(stamps, 0.005, 0.05, 0.001, moved, 1.0)
    for name, rows in files.items():
        write_tum(os.path.join(workdir, name + ".tum"), rows)
    return list(files)


CASES = [
    [],
    ["--align", "none"],
    ["--align", "sim3"],
    ["--align", "posyaw"],
    ["--align", "se3", "--n-align", "200"],
    ["--align", "sim3", "--delta", "10", "--delta-unit", "f"],
    ["--align", "se3", "--delta", "2", "--delta-unit", "m"],
    ["--align", "sim3", "--delta", "3", "--delta-unit", "m", "--pairs-from-reference"],
    # 0.6 s is a whole number of frames at every rate here: at 0.5 s and 25 Hz, 12 and 13 frames
    # tie exactly on the tolerance, and the last ulp of a subtraction would pick the pair.
    ["--align", "none", "--delta", "0.6", "--delta-unit", "s", "--max-diff", "0.004"],
    # evo's default pair selection (no --all_pairs): its defaults -d 1 -u f, and by path.
    ["--pairs", "spaced", "--delta", "1", "--delta-unit", "f"],
    ["--pairs", "spaced", "--align", "sim3", "--delta", "1.5", "--delta-unit", "m",
     "--pairs-from-reference"],
    ["--pairs", "spaced", "--align", "none", "--delta", "0.6", "--delta-unit", "s",
     "--max-diff", "0.004"],
]


def compare(ours, theirs, label):
    worst = 0.0
    failures = []
    for key, expected in theirs.items():
        got = ours.get(key, "<missing>")
        if isinstance(expected, str) or isinstance(expected, int) and not isinstance(expected, bool) \
                and key in ("matched", "pairs"):
            if got != expected:
                failures.append(f"{label}: {key} = {got}, reference {expected}")
            continue
        if expected is None or got is None:
            if got is not expected:
                failures.append(f"{label}: {key} = {got}, reference {expected}")
            continue
        diff = abs(got - expected)
        scale = max(abs(got), abs(expected))
        if diff > ABS_FLOOR:
            worst = max(worst, diff / scale)
        if diff > max(REL_TOL * scale, ABS_FLOOR):
            failures.append(f"{label}: {key} = {got!r}, reference {expected!r} "
                            f"(relative difference {diff / scale:.3g})")
    return worst, failures


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--viomc", required=True)
    parser.add_argument("--reference", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    names = make_files(args.workdir)
    gt = os.path.join(args.workdir, "gt.tum")
    worst, failures, runs = 0.0, [], 0
    for name in names:
        est = os.path.join(args.workdir, name + ".tum")
        for case in CASES:
            common = ["--groundtruth", gt, "--estimate", est] + case
            ours = subprocess.run([args.viomc, "eval", "--json"] + common, capture_output=True,
                                  text=True)
            theirs = subprocess.run([sys.executable, args.reference] + common,
                                    capture_output=True, text=True)
            label = name + " " + " ".join(case)
            if ours.returncode != 0 or theirs.returncode != 0:
                failures.append(f"{label}: exit {ours.returncode} / {theirs.returncode}: "
                                f"{ours.stderr.strip()} {theirs.stderr.strip()}")
                continue
            w, f = compare(json.loads(ours.stdout), json.loads(theirs.stdout), label)
            worst = max(worst, w)
            failures += f
            runs += 1
    print(f"{runs} comparisons, max relative difference {worst:.3g} (tolerance {REL_TOL:g})")
    for f in failures:
        print("MISMATCH " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
