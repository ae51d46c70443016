#!/usr/bin/env python3
"""Issue 21's tables from the study's sweeps (scripts/paper_study.sh), as markdown on stdout.

  paper_study_tables.py --paper DIR [--insertion DIR] [--old docs/paper-report.md]
                        [--new-report REPORT/report.md]

- NEES per block: for each setting and estimator, the mean over trials of each trial's mean NEES
  of a block (roll-pitch 2, yaw 1, position 3, velocity 3, pose 6 dof) with its 95 % Monte-Carlo
  interval (t quantile, N - 1 dof, from the spread of the per-trial means). A block is marked in
  band when the interval holds its dimension: a consistent estimator's expected NEES. (This is
  the test of the mean; the report's "NEES in band" is the per-frame chi-square band, which the
  frames' correlation within a trial makes too narrow for a trial mean: docs/swf.md, session 12.)
- Old against new: mean ATE, mean pose NEES and mean scale factor at the settings issue 21 names,
  the old run's from its report (docs/paper-report.md: ATE and rho; its per-setting mean NEES was
  not in the report, so "n/r" there), and the reports' "NEES in band" of both runs (the new one's
  from --new-report, the new run's report.md, once it is written).
- Insertion: the joint insertion (ekf) against the XIVO-style subfilter (ekf-xivo) per noise
  setting, paired on the same trials: mean ATE, the paired ratio with its 95 % interval, NEES.
Settings or estimators missing from a sweep are left out; the trials are read from the sweep's
checkpoints (state/), so a sweep in progress gives the trials it has done.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

BLOCKS = [("roll-pitch", "nees_roll_pitch_mean", 2), ("yaw", "nees_yaw_mean", 1),
          ("position", "nees_position_mean", 3), ("velocity", "nees_velocity_mean", 3),
          ("pose", "nees_pose_mean", 6)]
OLD_VS_NEW = ["noise-p0.5", "noise-p1", "noise-p2", "attribution-e10", "attribution-e40",
              "drift-b0.05-a0.5", "drift-b0.5-a0.5"]


def t975(dof):
    """The 97.5 % quantile of Student's t, to ~0.01 for dof >= 5 (1.96 + 2.4 / dof)."""
    return 1.96 + 2.4 / dof


def mean_interval(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, float("nan"), float("nan")
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    h = t975(n - 1) * sd / math.sqrt(n)
    return m, m - h, m + h


# A checkpoint row (docs/design.md, state/setting-INDEX.txt): estimator, trial, these columns of
# trials.csv in its order, then the trial's wall time.
STATE_COLUMNS = ["ate_se3_rmse", "ate_posyaw_rmse", "ate_none_rmse", "rpe_trans_rmse",
                 "rpe_rot_rmse_deg", "scale_factor", "nees_pose_mean", "nees_state_mean",
                 "nees_pose_in_band", "final_position_error_m", "frames", "features_in_state_mean",
                 "gating_rejections", "nees_roll_pitch_mean", "nees_yaw_mean",
                 "nees_position_mean", "nees_velocity_mean", "diverged", "diverged_reason"]


def read_state(folder):
    """The trials.csv rows (as dicts, the columns the tables use) of the sweep's checkpoints,
    state/setting-INDEX.txt: the authoritative copy, current while the sweep runs, where
    trials.csv is rewritten only when it stops."""
    with open(os.path.join(folder, "manifest.json")) as f:
        settings = json.load(f)["settings"]
    out = []
    for s in settings:
        path = os.path.join(folder, "state", f"setting-{s['index']}.txt")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            lines = f.read().split("\n")
        if not lines[0].startswith("viomc-setting-state ") or not lines[4].startswith("rows "):
            sys.exit(f"paper_study_tables: {path}:1: not a version 2 checkpoint")
        count = int(lines[4].split()[1])
        for n, line in enumerate(lines[5:5 + count], start=6):
            cells = line.split(",")
            if len(cells) != len(STATE_COLUMNS) + 3:
                sys.exit(f"paper_study_tables: {path}:{n}: {len(cells)} fields, not "
                         f"{len(STATE_COLUMNS) + 3}")
            r = {"setting_name": s["name"], "estimator": cells[0], "trial": cells[1]}
            r.update(zip(STATE_COLUMNS, cells[2:]))
            out.append(r)
    return out


def read_trials(folder):
    """{(setting_name, estimator): [row, ...]} of the trials that did not diverge, in setting
    order; the setting order as a list. From the checkpoints when the folder has them, else from
    trials.csv."""
    if os.path.isdir(os.path.join(folder, "state")):
        table = read_state(folder)
    else:
        path = os.path.join(folder, "trials.csv")
        if not os.path.exists(path):
            sys.exit(f"paper_study_tables: {folder}: neither state/ nor trials.csv (run the sweep)")
        with open(path, newline="") as f:
            table = list(csv.DictReader(f))
    rows, order = {}, []
    for r in table:
        key = (r["setting_name"], r["estimator"])
        if r["setting_name"] not in order:
            order.append(r["setting_name"])
        rows.setdefault(key, [])
        if r["diverged"] == "0":
            rows[key].append(r)
    return rows, order


def g(x, digits=3):
    return f"{x:.{digits}g}"


def nees_table(rows, order):
    print("| setting | estimator | trials | " +
          " | ".join(f"{name} ({d})" for name, _, d in BLOCKS) + " |")
    print("|---|---|---|" + "---|" * len(BLOCKS))
    for setting in order:
        for (s, estimator), rs in rows.items():
            if s != setting or not rs:
                continue
            cells = []
            for _, column, d in BLOCKS:
                m, lo, hi = mean_interval([float(r[column]) for r in rs])
                mark = "**in**" if lo <= d <= hi else ("low" if hi < d else "high")
                cells.append(f"{g(m)} [{g(lo)}, {g(hi)}] {mark}")
            print(f"| {setting} | {estimator} | {len(rs)} | " + " | ".join(cells) + " |")


def report_values(path):
    """{(setting, estimator): (mean ATE, mean rho, NEES in band)} from a report.md's setting
    tables; "NEES in band" is the report's: the fraction of frames whose pose NEES averaged over
    the setting's trials lies in its chi-square band (from the sweep's stats, not the trials)."""
    out = {}
    if not path or not os.path.exists(path):
        return out
    header = None
    for line in open(path):
        if line.startswith("| setting |"):
            header = [c.strip() for c in line.strip().strip("|").split("|")]
            continue
        if header and line.startswith("| ") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) != len(header) or "ATE mean [m]" not in header:
                continue
            row = dict(zip(header, cells))
            try:
                out[(row["setting"], row["estimator"])] = (float(row["ATE mean [m]"]),
                                                           float(row["rho mean"]),
                                                           float(row["NEES in band"]))
            except (KeyError, ValueError):
                pass
    return out


def old_vs_new(rows, old, new_report):
    """Old against new at the settings of OLD_VS_NEW: the new means from the trials, the old
    run's from its report (its mean pose NEES per setting was not in the report: "n/r"), the
    fraction of frames in band from both reports (new: "n/r" until the new report exists)."""
    print("| setting | estimator | ATE mean old [mm] | ATE mean new [mm] | pose NEES old | "
          "pose NEES new | NEES in band old | NEES in band new | rho mean old | rho mean new |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for setting in OLD_VS_NEW:
        for estimator in ("ekf", "swf"):
            rs = rows.get((setting, estimator))
            if not rs:
                continue
            ate = sum(float(r["ate_se3_rmse"]) for r in rs) / len(rs)
            nees = sum(float(r["nees_pose_mean"]) for r in rs) / len(rs)
            rho = sum(float(r["scale_factor"]) for r in rs) / len(rs)
            o = old.get((setting, estimator))
            n = new_report.get((setting, estimator))
            o_ate = g(1e3 * o[0]) if o else "n/r"
            o_rho = f"{o[1]:.4g}" if o else "n/r"
            o_band = g(o[2], 2) if o else "n/r"
            n_band = g(n[2], 2) if n else "n/r"
            print(f"| {setting} | {estimator} | {o_ate} | {g(1e3 * ate)} | n/r | {g(nees)} | "
                  f"{o_band} | {n_band} | {o_rho} | {rho:.4g} |")


def insertion_table(rows, order):
    print("| setting | trials | ATE joint [mm] | ATE subfilter [mm] | paired ratio subfilter / "
          "joint [95 %] | pose NEES joint | pose NEES subfilter |")
    print("|---|---|---|---|---|---|---|")
    for setting in order:
        joint = {r["trial"]: r for r in rows.get((setting, "ekf"), [])}
        xivo = {r["trial"]: r for r in rows.get((setting, "ekf-xivo"), [])}
        trials = sorted(set(joint) & set(xivo), key=int)
        if not trials:
            continue
        a = [float(joint[t]["ate_se3_rmse"]) for t in trials]
        b = [float(xivo[t]["ate_se3_rmse"]) for t in trials]
        m, lo, hi = mean_interval([math.log(y / x) for x, y in zip(a, b)])
        nj = sum(float(joint[t]["nees_pose_mean"]) for t in trials) / len(trials)
        nx = sum(float(xivo[t]["nees_pose_mean"]) for t in trials) / len(trials)
        print(f"| {setting} | {len(trials)} | {g(1e3 * sum(a) / len(a))} | "
              f"{g(1e3 * sum(b) / len(b))} | {math.exp(m):.3f} [{math.exp(lo):.3f}, "
              f"{math.exp(hi):.3f}] | {g(nj)} | {g(nx)} |")
    print()
    print("Paired ratio: the geometric mean of the per-trial ATE ratios, its interval from the "
          "t interval of the mean log ratio.")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--paper", required=True, help="the paper sweep's folder")
    p.add_argument("--insertion", help="the insertion sweep's folder (ekf, ekf-xivo)")
    p.add_argument("--old", default=None, help="the old run's report.md (old against new)")
    p.add_argument("--new-report", default=None,
                   help="the new run's report.md (its NEES in band, old against new)")
    a = p.parse_args()
    rows, order = read_trials(a.paper)
    print("## NEES per block (mean over trials, 95 % Monte-Carlo interval)\n")
    nees_table(rows, order)
    print("\n## Old against new\n")
    old_vs_new(rows, report_values(a.old), report_values(a.new_report))
    if a.insertion:
        irows, iorder = read_trials(a.insertion)
        print("\n## Joint against XIVO-style (subfilter) insertion\n")
        insertion_table(irows, iorder)


if __name__ == "__main__":
    main()
