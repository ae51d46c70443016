#!/usr/bin/python3
"""Independent re-implementation, in numpy only, of the trajectory metrics of evo
(github.com/MichaelGrupp/evo: evo_ape, evo_rpe with and without --all_pairs, -a / -as), for
checking `viomc eval` without making evo a dependency.

Written from the definitions (evo's sync, geometry, filters and metrics modules were read to
pin down each convention; no code is taken from them), deliberately along different numerical
routes from the C++ code (4x4 matrices, a brute-force nearest-stamp search, arccos-free angle
from the skew part, a 2-D Kabsch solution for posyaw, arc lengths summed per query):

  association   the shorter stamp list drives (the estimate on equal lengths); each of its
                stamps takes the argmin of |other - t| and is kept when that is <= max_diff
  alignment     Umeyama 1991 of estimate positions onto reference positions, covariance with
                1/n, reflection fixed by det(U) det(V); sim3 scale trace(D S) / sigma_x^2;
                the estimate becomes (R_a R, s R_a p + t_a)
  APE           |p_est - p_ref| per frame: rmse, mean, median, std (population), min, max;
                rotation angle of R_est^T R_ref in degrees
  RPE           E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) on the aligned estimate; pairs (i, i + d) for
                frames; for metres evo's bounded binary search for the j whose path length
                from i is nearest to d within d (1 +- tol), on the estimate unless
                --pairs-from-reference; for seconds (viomc's own unit, absent from evo) the
                same search on t_j - t_i with the tolerance min(tol d, median spacing / 2)
  posyaw        (not in evo) yaw about z + translation, here by a 2-D Kabsch fit of the
                horizontal components
  scale_factor  mean of |p_est - mean p_est| / |p_ref - mean p_ref| over frames whose
                reference norm exceeds 0.1 m; sim3_scale the Umeyama scale on all frames

Prints one JSON object with the keys of `viomc eval --json`.
"""
import argparse
import json
import math
import sys

import numpy as np


def read_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            rows.append([float(v) for v in text.split()])
    data = np.array(rows, dtype=float)
    stamps, xyz, quat_xyzw = data[:, 0], data[:, 1:4], data[:, 4:8]
    poses = []
    for p, q in zip(xyz, quat_xyzw):
        x, y, z, w = q / np.linalg.norm(q)
        rot = np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ])
        pose = np.eye(4)
        pose[:3, :3] = rot
        pose[:3, 3] = p
        poses.append(pose)
    return stamps, poses


def associate(t_ref, t_est, max_diff):
    ref_drives = len(t_ref) < len(t_est)
    driving, other = (t_ref, t_est) if ref_drives else (t_est, t_ref)
    ref_ids, est_ids = [], []
    for i, t in enumerate(driving):
        diffs = np.abs(other - t)
        j = int(np.argmin(diffs))
        if diffs[j] <= max_diff:
            ref_ids.append(i if ref_drives else j)
            est_ids.append(j if ref_drives else i)
    return ref_ids, est_ids


def umeyama(x, y, with_scale):
    """x, y: 3 x n. Returns r, t, c with y ~ c r x + t."""
    n = x.shape[1]
    mx, my = x.mean(axis=1), y.mean(axis=1)
    xc, yc = x - mx[:, None], y - my[:, None]
    var_x = np.sum(xc * xc) / n
    cov = yc @ xc.T / n
    u, d, vt = np.linalg.svd(cov)
    if np.count_nonzero(d > np.finfo(float).eps) < 2:
        raise ValueError("degenerate")
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[2, 2] = -1.0
    r = u @ s @ vt
    c = np.trace(np.diag(d) @ s) / var_x if with_scale else 1.0
    return r, my - c * r @ mx, c


def posyaw(x, y):
    mx, my = x.mean(axis=1), y.mean(axis=1)
    xc, yc = (x - mx[:, None])[:2], (y - my[:, None])[:2]
    u, _, vt = np.linalg.svd(yc @ xc.T)
    s = np.diag([1.0, np.sign(np.linalg.det(u @ vt))])
    r2 = u @ s @ vt
    r = np.eye(3)
    r[:2, :2] = r2
    return r, my - r @ mx, 1.0


def angle_of(rot):
    skew = 0.5 * np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])
    return math.atan2(np.linalg.norm(skew), 0.5 * (np.trace(rot) - 1.0))


def inverse(pose):
    out = np.eye(4)
    out[:3, :3] = pose[:3, :3].T
    out[:3, 3] = -pose[:3, :3].T @ pose[:3, 3]
    return out


def stats(values):
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return {k: None for k in ("rmse", "mean", "median", "std", "min", "max")}
    return {"rmse": math.sqrt(np.mean(v ** 2)), "mean": float(np.mean(v)),
            "median": float(np.median(v)), "std": float(np.std(v)), "min": float(np.min(v)),
            "max": float(np.max(v))}


def bounded_search(length, n, target, lower, upper):
    """evo's bounded binary search over j for length(j) nearest to target within the bounds."""
    start, end = 0, n - 1
    while start <= end:
        mid = (start + end) // 2
        value = length(mid)
        if lower <= value <= upper:
            residual = abs(value - target)
            if abs(length(mid - 1) - target) <= residual:
                end = mid - 1
                continue
            if abs(length(mid + 1) - target) < residual:
                start = mid + 1
                continue
            return mid
        if target < value:
            end = mid - 1
        else:
            start = mid + 1
    return None


def seconds_tolerance(stamps, delta, rel_tol):
    """The tolerance of the seconds unit: rel_tol * delta, capped at half the median spacing."""
    spacing = np.diff(stamps)
    spacing = spacing[spacing > 0]
    tol = delta * rel_tol
    if spacing.size:
        tol = min(tol, 0.5 * float(np.median(spacing)))
    return tol


def rpe_pairs(stamps, poses, delta, unit, rel_tol):
    n = len(poses)
    if unit == "f":
        d = int(delta)
        return [(i, i + d) for i in range(n) if i + d < n]
    if unit == "m":
        positions = np.array([p[:3, 3] for p in poses])
        steps = np.linalg.norm(positions[1:] - positions[:-1], axis=1)
        tol = delta * rel_tol

        def length_from(i):
            return lambda j: float(np.sum(steps[i:max(j, i)])) if j >= i else 0.0
    else:
        tol = seconds_tolerance(stamps, delta, rel_tol)

        def length_from(i):
            return lambda j: float(stamps[min(j, n - 1)] - stamps[i]) if j >= i else 0.0
    pairs = []
    for i in range(n):
        j = bounded_search(length_from(i), n, delta, delta - tol, delta + tol)
        if j is not None:
            pairs.append((i, j))
    return pairs


def spaced_pairs(stamps, poses, delta, unit, rel_tol):
    """evo's default selection (no --all_pairs): consecutive anchor ids."""
    n = len(poses)
    if unit == "f":
        ids = list(range(0, n, int(delta)))
    elif unit == "m":
        ids, walked = [], 0.0
        for i in range(1, n):
            walked += float(np.linalg.norm(poses[i][:3, 3] - poses[i - 1][:3, 3]))
            if walked >= delta:
                ids.append(i)
                walked = 0.0
    else:
        cap = seconds_tolerance(stamps, delta, rel_tol)
        ids = [0] if n else []
        for i in range(1, n):
            if stamps[i] - stamps[ids[-1]] >= delta - cap:
                ids.append(i)
    return list(zip(ids[:-1], ids[1:]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--groundtruth", required=True)
    parser.add_argument("--estimate", required=True)
    parser.add_argument("--align", default="se3", choices=["none", "se3", "sim3", "posyaw"])
    parser.add_argument("--n-align", type=int, default=-1)
    parser.add_argument("--delta", type=float, default=1.0)
    parser.add_argument("--delta-unit", default="s", choices=["f", "s", "m"])
    parser.add_argument("--delta-tolerance", type=float, default=0.1)
    parser.add_argument("--pairs-from-reference", action="store_true")
    parser.add_argument("--pairs", default="all", choices=["all", "spaced"])
    parser.add_argument("--max-diff", type=float, default=0.01)
    args = parser.parse_args()

    t_ref, q_all = read_tum(args.groundtruth)
    t_est, p_all = read_tum(args.estimate)
    ref_ids, est_ids = associate(t_ref, t_est, args.max_diff)
    if not ref_ids:
        sys.exit("no matching stamps")
    stamps = t_ref[ref_ids]
    ref = [q_all[i] for i in ref_ids]
    est = [p_all[i] for i in est_ids]
    x = np.array([p[:3, 3] for p in est]).T
    y = np.array([q[:3, 3] for q in ref]).T
    count = x.shape[1] if args.n_align < 0 else min(args.n_align, x.shape[1])
    if args.align == "none":
        r_a, t_a, s_a = np.eye(3), np.zeros(3), 1.0
    elif args.align == "posyaw":
        r_a, t_a, s_a = posyaw(x[:, :count], y[:, :count])
    else:
        r_a, t_a, s_a = umeyama(x[:, :count], y[:, :count], args.align == "sim3")
    aligned = []
    for p in est:
        a = np.eye(4)
        a[:3, :3] = r_a @ p[:3, :3]
        a[:3, 3] = s_a * r_a @ p[:3, 3] + t_a
        aligned.append(a)

    ate = stats([np.linalg.norm(a[:3, 3] - q[:3, 3]) for a, q in zip(aligned, ref)])
    ate_rot = stats([math.degrees(angle_of(a[:3, :3].T @ q[:3, :3])) for a, q in zip(aligned, ref)])

    select = spaced_pairs if args.pairs == "spaced" else rpe_pairs
    pairs = select(stamps, ref if args.pairs_from_reference else aligned, args.delta,
                   args.delta_unit, args.delta_tolerance)
    rpe_t, rpe_r = [], []
    for i, j in pairs:
        e = inverse(inverse(ref[i]) @ ref[j]) @ (inverse(aligned[i]) @ aligned[j])
        rpe_t.append(np.linalg.norm(e[:3, 3]))
        rpe_r.append(math.degrees(angle_of(e[:3, :3])))
    rpe_trans, rpe_rot = stats(rpe_t), stats(rpe_r)

    yc = y - y.mean(axis=1)[:, None]
    xc = x - x.mean(axis=1)[:, None]
    ref_norm = np.linalg.norm(yc, axis=0)
    keep = ref_norm > 0.1
    rho = float(np.mean(np.linalg.norm(xc, axis=0)[keep] / ref_norm[keep])) if keep.any() else None
    try:
        sim3_scale = umeyama(x, y, True)[2]
    except ValueError:
        sim3_scale = None

    out = {
        "matched": len(ref_ids), "alignment": args.align,
        "ate_rmse": ate["rmse"], "ate_mean": ate["mean"], "ate_median": ate["median"],
        "ate_std": ate["std"], "ate_min": ate["min"], "ate_max": ate["max"],
        "ate_rot_rmse_deg": ate_rot["rmse"], "ate_rot_mean_deg": ate_rot["mean"],
        "ate_rot_max_deg": ate_rot["max"],
        "pairs": len(pairs), "rpe_delta": args.delta, "rpe_delta_unit": args.delta_unit,
        "rpe_pairs": args.pairs,
        "rpe_trans_rmse": rpe_trans["rmse"], "rpe_trans_mean": rpe_trans["mean"],
        "rpe_trans_median": rpe_trans["median"], "rpe_trans_max": rpe_trans["max"],
        "rpe_rot_rmse_deg": rpe_rot["rmse"], "rpe_rot_mean_deg": rpe_rot["mean"],
        "rpe_rot_median_deg": rpe_rot["median"], "rpe_rot_max_deg": rpe_rot["max"],
        "scale_factor": rho, "sim3_scale": sim3_scale,
    }
    print(json.dumps(out, indent=2, sort_keys=True))


if __name__ == "__main__":
    main()
