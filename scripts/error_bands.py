#!/usr/bin/python3
"""Splits an estimate's aligned position error into a fast and a slow part (docs/swf.md).

usage: scripts/error_bands.py GROUNDTRUTH.tum ESTIMATE.tum [ESTIMATE.tum ...] [--window-s 1]
                              [--max-diff 0.01]

Each estimate is associated with the groundtruth and aligned by the SE(3) of least squares
(Umeyama without scale, as ATE se3 in metrics.json), both as evo does. The residual e(t) is
split into its centred moving mean over --window-s seconds (the slow part: drift and its shape)
and the rest (the fast part: frame-to-frame jitter); both are RMS over the frames a full window
covers. The two add in quadrature to about the ATE. Needs numpy (/usr/bin/python3 on Debian).
"""
import argparse
import os
import sys

import numpy as np

# The alignment is the one `viomc eval` is checked against (viomc_evo_agreement): evo's
# association and Umeyama, in tests/evaluation/evo_reference.py.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests",
                                "evaluation"))
from evo_reference import associate, read_tum, umeyama  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("groundtruth")
    parser.add_argument("estimates", nargs="+")
    parser.add_argument("--window-s", type=float, default=1.0)
    parser.add_argument("--max-diff", type=float, default=0.01,
                        help="largest stamp difference of an associated pair, s (evo's default)")
    args = parser.parse_args()
    t_ref, poses_ref = read_tum(args.groundtruth)
    print("estimate, ATE se3 mm, slow part mm, fast part mm")
    for path in args.estimates:
        t_est, poses_est = read_tum(path)
        ref_ids, est_ids = associate(t_ref, t_est, args.max_diff)
        if len(est_ids) < 3:
            sys.exit(f"{path}: fewer than 3 stamps associated with {args.groundtruth}")
        x = np.array([poses_est[i][:3, 3] for i in est_ids]).T
        y = np.array([poses_ref[i][:3, 3] for i in ref_ids]).T
        R, t, _ = umeyama(x, y, with_scale=False)
        e = (R @ x + t[:, None] - y).T
        dt = np.median(np.diff(t_est[est_ids]))
        k = max(1, int(round(args.window_s / dt)))
        slow = np.array([np.convolve(e[:, i], np.ones(k) / k, mode="same") for i in range(3)]).T
        inner = slice(k, len(e) - k)
        rms = lambda v: np.sqrt(np.mean(np.sum(v[inner] ** 2, axis=1))) * 1e3
        ate = np.sqrt(np.mean(np.sum(e**2, axis=1))) * 1e3
        print(f"{path}, {ate:.2f}, {rms(slow):.2f}, {rms(e - slow):.2f}")


if __name__ == "__main__":
    main()
