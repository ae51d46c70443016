#!/usr/bin/python3
"""Splits an estimate's aligned position error into a fast and a slow part (docs/swf.md).

usage: scripts/error_bands.py GROUNDTRUTH.tum ESTIMATE.tum [ESTIMATE.tum ...] [--window-s 1]

Each estimate is aligned to the groundtruth by the SE(3) of least squares over the timestamps
they share (Umeyama without scale, as ATE se3 in metrics.json). The residual e(t) is split into
its centred moving mean over --window-s seconds (the slow part: drift and its shape) and the
rest (the fast part: frame-to-frame jitter); both are RMS over the frames a full window covers.
The two add in quadrature to about the ATE. Needs numpy (/usr/bin/python3 on Debian).
"""
import argparse
import sys

import numpy as np


def load_tum(path):
    rows = np.loadtxt(path, comments="#", ndmin=2)
    if rows.shape[1] != 8:
        sys.exit(f"{path}:1: expected 8 columns (t x y z qx qy qz qw), got {rows.shape[1]}")
    return rows


def align(A, B):
    """R, t minimizing sum |R a + t - b|^2 (rows of A, B)."""
    ma, mb = A.mean(axis=0), B.mean(axis=0)
    U, _, Vt = np.linalg.svd((A - ma).T @ (B - mb))
    D = np.eye(3)
    D[2, 2] = np.sign(np.linalg.det(Vt.T @ U.T))
    R = Vt.T @ D @ U.T
    return R, mb - R @ ma


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("groundtruth")
    parser.add_argument("estimates", nargs="+")
    parser.add_argument("--window-s", type=float, default=1.0)
    args = parser.parse_args()
    gt = load_tum(args.groundtruth)
    by_ms = {round(t * 1e3): i for i, t in enumerate(gt[:, 0])}
    print("estimate, ATE se3 mm, slow part mm, fast part mm")
    for path in args.estimates:
        est = load_tum(path)
        keep = [round(t * 1e3) in by_ms for t in est[:, 0]]
        est = est[keep]
        if len(est) < 3:
            sys.exit(f"{path}: fewer than 3 timestamps shared with {args.groundtruth}")
        ref = gt[[by_ms[round(t * 1e3)] for t in est[:, 0]]]
        R, t = align(est[:, 1:4], ref[:, 1:4])
        e = est[:, 1:4] @ R.T + t - ref[:, 1:4]
        dt = np.median(np.diff(est[:, 0]))
        k = max(1, int(round(args.window_s / dt)))
        slow = np.array([np.convolve(e[:, i], np.ones(k) / k, mode="same") for i in range(3)]).T
        inner = slice(k, len(e) - k)
        rms = lambda x: np.sqrt(np.mean(np.sum(x[inner] ** 2, axis=1))) * 1e3
        ate = np.sqrt(np.mean(np.sum(e**2, axis=1))) * 1e3
        print(f"{path}, {ate:.2f}, {rms(slow):.2f}, {rms(e - slow):.2f}")


if __name__ == "__main__":
    main()
