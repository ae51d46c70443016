#!/usr/bin/python3
"""The batch estimate's Monte-Carlo error against the smoothing Cramer-Rao bound (docs/batch.md).

Reads a world's ground truth (`viomc simulate`: groundtruth.csv), its bound (`viomc bound`:
bound.csv) and N runs of `viomc run --estimator batch --seed n` (states.csv, the smoothed
trajectory with its covariances), and prints:

  - per block (position, rotation) the pooled trace ratio
        R = sum_k tr(M_k) / sum_k tr(B_k),   M_k = 1/N sum_n e_n,k e_n,k^T
    over every frame k (B_k the smoothing bound). R is the mean over trials of
    r_n = sum_k |e_n,k|^2 / sum_k tr(B_k), and the trials are independent, so its Monte-Carlo
    95% interval is R +- t_{0.975, N-1} std(r_n) / sqrt(N) (the frames of one trial are
    correlated; they are not counted as independent);
  - the pose NEES (6 dof, the estimate's own covariance): its mean over trials and frames with
    the same per-trial interval, and the fraction of frames whose average over the N trials lies
    in the chi-square 95% band of such an average, [Q(0.025, 6N) / N, Q(0.975, 6N) / N]
    (Wilson-Hilferty quantiles, ~1e-3 relative at 6N >= 100).

Errors as in docs/design.md section 6.1: rotation Log(R^T R_hat), position T_hat - T.

Usage: batch_bound_check.py WORLD_DIR BOUND_DIR RUN_DIR...
"""

import math
import os
import sys

import numpy as np

Z975 = 1.959963984540054


def log_so3(R):
    """Rotation vectors of a stack of rotation matrices (n, 3, 3)."""
    cos = np.clip((np.trace(R, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    w = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], 1)
    scale = np.where(angle < 1e-8, 0.5, angle / (2.0 * np.sin(np.maximum(angle, 1e-300))))
    return w * scale[:, None]


def quat_to_matrix(q):
    """Rotation matrices of Hamilton quaternions stored x, y, z, w (n, 4)."""
    q = q / np.linalg.norm(q, axis=1)[:, None]
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], 1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], 1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], 1)], 1)


def chi2_quantile(p, dof):
    """Wilson-Hilferty approximation of the chi-square quantile."""
    # Acklam-free: the normal quantile for the two p used here.
    z = {0.025: -Z975, 0.975: Z975}[p]
    h = 2.0 / (9.0 * dof)
    return dof * (1.0 - h + z * math.sqrt(h)) ** 3


def t975(dof):
    """Student-t 0.975 quantile (Cornish-Fisher to 1/dof^2; ~1e-3 at dof >= 10)."""
    z = Z975
    return z + (z ** 3 + z) / (4 * dof) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof ** 2)


def main(world, bound_dir, runs):
    truth = np.loadtxt(os.path.join(world, "groundtruth.csv"), delimiter=",", skiprows=1)
    truth_t = truth[:, 0].astype(np.int64)
    bound = {}
    with open(os.path.join(bound_dir, "bound.csv")) as f:
        next(f)
        for line in f:
            fields = line.strip().split(",")
            if fields[1] == "smoothing":
                bound[round(float(fields[0]) * 1e9)] = (float(fields[9]), float(fields[8]))
    iu = np.triu_indices(15)
    per_trial = {"position": [], "rotation": []}
    nees_trial, nees_frames = [], None
    for run in runs:
        s = np.loadtxt(os.path.join(run, "states.csv"), delimiter=",", skiprows=1)
        t = s[:, 0].astype(np.int64)
        idx = np.searchsorted(truth_t, t)
        assert np.all(truth_t[idx] == t), run
        R_true = quat_to_matrix(truth[idx, 4:8])
        R_est = quat_to_matrix(s[:, 4:8])
        e_rot = log_so3(np.einsum("nji,njk->nik", R_true, R_est))
        e_pos = s[:, 1:4] - truth[idx, 1:4]
        B = np.array([bound[k] for k in t])  # (trace_pos, trace_rot)
        per_trial["position"].append((np.sum(e_pos ** 2), np.sum(B[:, 0])))
        per_trial["rotation"].append((np.sum(e_rot ** 2), np.sum(B[:, 1])))
        P = np.zeros((len(t), 15, 15))
        P[:, iu[0], iu[1]] = s[:, 17:]
        P = P + np.transpose(P, (0, 2, 1)) - P * np.eye(15)
        e = np.concatenate([e_rot, e_pos], 1)
        nees = np.einsum("ni,ni->n", e, np.linalg.solve(P[:, :6, :6], e[:, :, None])[:, :, 0])
        nees_trial.append(nees)
    n = len(runs)
    print("%d trials, %d frames each" % (n, len(nees_trial[0])))
    for block, pairs in per_trial.items():
        r = np.array([a / b for a, b in pairs])
        mean, half = r.mean(), t975(n - 1) * r.std(ddof=1) / math.sqrt(n)
        print("%s: sample / bound trace ratio %.3f, 95%% MC interval [%.3f, %.3f]"
              % (block, mean, mean - half, mean + half))
    frames = min(len(v) for v in nees_trial)
    nees = np.array([v[:frames] for v in nees_trial])
    per = nees.mean(1)
    half = t975(n - 1) * per.std(ddof=1) / math.sqrt(n)
    lo, hi = chi2_quantile(0.025, 6 * n) / n, chi2_quantile(0.975, 6 * n) / n
    average = nees.mean(0)
    inside = np.mean((average >= lo) & (average <= hi))
    print("pose NEES: mean %.3f, 95%% MC interval [%.3f, %.3f]; per-frame average in "
          "[%.3f, %.3f] at %.3f of the frames" % (per.mean(), per.mean() - half,
                                                   per.mean() + half, lo, hi, inside))


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
