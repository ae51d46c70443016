#!/usr/bin/python3
"""The smoother's designs against the EKF on paired 80 s trials: ATE against CPU (docs/swf.md).

usage: scripts/swf_designs.py --out DIR [--viomc build/experiments/viomc] [--jobs 2]
           [--trial-set screen|sigmas] --design NAME=OPTION=VALUE,... [--design ...]

Every design is `swf` with the given options (as `viomc run --variant NAME=swf:...`), run with
`ekf` on the same trials of the noise sweep (master seed 0). --trial-set screen (the default):
eight trials, world 0 at 1 px, trials 0-3 of setting 3; world 1 at 1 px, trials 0-1; world 0 at
2 px, trials 0-1 of setting 7. --trial-set sigmas: world 0, trials 0-3 of the settings at 0.5, 1
and 2 px (1, 3 and 7), the first four trials of each of those settings in `viomc sweep --preset
noise`. A run whose DIR/NAME-wW-pP-tI/metrics.json exists is not repeated. Writes DIR/designs.csv
(per design: mean ATE, mean paired ATE ratio to the EKF, trials better than the EKF, mean pose
and yaw NEES, CPU user seconds per trial, and the mean ATE and pose NEES per sigma) and
DIR/designs.png (the ratio against the CPU). Needs matplotlib (/usr/bin/python3 on Debian).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

# (world seed, setting index, sigma px, trial index)
TRIAL_SETS = {
    "screen": [(0, 3, 1.0, 0), (0, 3, 1.0, 1), (0, 3, 1.0, 2), (0, 3, 1.0, 3),
               (1, 3, 1.0, 0), (1, 3, 1.0, 1), (0, 7, 2.0, 0), (0, 7, 2.0, 1)],
    "sigmas": [(0, setting, sigma, index) for setting, sigma in ((1, 0.5), (3, 1.0), (7, 2.0))
               for index in range(4)],
}
TITLES = {"screen": "8 paired 80 s trials (worlds 0-1, 1 and 2 px)",
          "sigmas": "12 paired 80 s trials (world 0, 4 each at 0.5, 1 and 2 px)"}


def run(viomc, out, name, variant, trial):
    """Runs one trial (unless done); returns (metrics, CPU user seconds)."""
    world, setting, sigma, index = trial
    folder = os.path.join(out, f"{name}-w{world}-p{sigma:g}-t{index}")
    cpu_file = folder + ".cpu"
    if not os.path.exists(os.path.join(folder, "metrics.json")):
        cmd = [viomc, "run", "--estimator", name, "--world-seed", str(world), "--seed", "0",
               "--setting", str(setting), "--trial", str(index), "--sigma-px", f"{sigma:g}",
               "--assumed-sigma-px", f"{sigma:g}", "--out", folder]
        if variant:
            cmd += ["--variant", f"{name}=swf:{variant}"]
        # stderr to a file, not a pipe: nobody reads a pipe while wait4 waits, and a full one
        # would block the run.
        with open(folder + ".log", "w") as log:
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=log)
            _, status, usage = os.wait4(p.pid, 0)
        if status != 0:
            with open(folder + ".log") as log:
                err = log.read().strip().splitlines()
            sys.exit(f"{' '.join(cmd)}: exit {status >> 8}: {err[-1] if err else ''}")
        with open(cpu_file, "w") as f:
            f.write(f"{usage.ru_utime}\n")
    with open(os.path.join(folder, "metrics.json")) as f:
        metrics = json.load(f)
    with open(cpu_file) as f:
        return metrics, float(f.read())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--viomc", default="build/experiments/viomc")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--trial-set", choices=sorted(TRIAL_SETS), default="screen")
    parser.add_argument("--design", action="append", default=[], help="NAME=OPTION=VALUE,...")
    args = parser.parse_args()
    trials = TRIAL_SETS[args.trial_set]
    designs = [("ekf", "")]
    for d in args.design:
        name, _, options = d.partition("=")
        if not name or not options:
            sys.exit(f"--design {d}: expected NAME=OPTION=VALUE,...")
        designs.append((name, options))
    os.makedirs(args.out, exist_ok=True)
    jobs = [(name, options, trial) for name, options in designs for trial in trials]
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda j: run(args.viomc, args.out, *j), jobs))
    by_design = {}
    for (name, _, _), result in zip(jobs, results):
        by_design.setdefault(name, []).append(result)
    ekf_ate = [m["ate_se3_rmse"] for m, _ in by_design["ekf"]]
    rows = []
    for name, _ in designs:
        r = by_design[name]
        ate = [m["ate_se3_rmse"] for m, _ in r]
        ratio = [a / e for a, e in zip(ate, ekf_ate)]
        mean = lambda xs: sum(xs) / len(xs)
        rows.append({"design": name, "mean_ate_mm": 1e3 * mean(ate), "ratio_to_ekf": mean(ratio),
                     "better_than_ekf": sum(x < 1 for x in ratio),
                     "nees_pose": mean([m["nees_pose_mean"] for m, _ in r]),
                     "nees_yaw": mean([m["nees_yaw_mean"] for m, _ in r]),
                     "cpu_s": mean([c for _, c in r])})
        for sigma in sorted({t[2] for t in trials}):
            at = [m for (m, _), t in zip(r, trials) if t[2] == sigma]
            rows[-1][f"ate_mm_p{sigma:g}"] = 1e3 * mean([m["ate_se3_rmse"] for m in at])
            rows[-1][f"nees_pose_p{sigma:g}"] = mean([m["nees_pose_mean"] for m in at])
    with open(os.path.join(args.out, "designs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for row in rows:
        print(", ".join(f"{v:.3f}" if isinstance(v, float) else str(v) for v in row.values()))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for row in rows:
        # The default smoother (the design named "default") stands out, its label below the point.
        default = row["design"] == "default"
        color = "C3" if row["design"] == "ekf" else "C2" if default else "C0"
        ax.plot(row["cpu_s"], row["ratio_to_ekf"], "o", color=color, ms=8 if default else 6)
        ax.annotate(row["design"], (row["cpu_s"], row["ratio_to_ekf"]), fontsize=8 if default else 7,
                    xytext=(-14, -13) if default else (4, 2), textcoords="offset points",
                    color=color if default else "black")
    ax.axhline(1.0, color="gray", lw=0.8)
    ax.set_yscale("log")
    ax.set_yticks([1, 1.25, 1.5, 2, 3, 4, 6])
    ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("CPU user s per 80 s trial")
    ax.set_ylabel("mean paired ATE / EKF's")
    ax.set_title("swf designs on " + TITLES[args.trial_set])
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "designs.png"), dpi=120)


if __name__ == "__main__":
    main()
