"""Figures, tables and checked findings of one viomc sweep.

`viomc report` reads the sweep folder (manifest and per-setting checkpoints), derives the
per-frame series that need the project's C++ code (sample-covariance norms from the exact sums,
average NEES with its chi-square band, the ground-truth path of the sweep's world) and writes
them to report_data.json. This script turns that file into

    figures/*.png (--dpi, 200 by default) and figures/*.svg
    index.html    one page: configuration, tables, figures, findings, benchmark
    report.md     the same tables and findings as Markdown

Only the Python standard library, numpy and Debian's matplotlib are used. Run it with
/usr/bin/python3 (a python3 earlier on PATH may lack matplotlib).
"""

import argparse
import html
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

EXPERIMENTS = ["noise", "noise-inflated", "drift", "attribution"]
TITLES = {
    "noise": "Gaussian noise, assumed sigma = sigma_p",
    "noise-inflated": "Gaussian noise, assumed sigma = sigma_p + 0.25",
    "drift": "Drift (no white noise)",
    "attribution": "Attribution errors (no white noise, assumed sigma = 0.5 px)",
}
METRICS = {
    "ate": ("ATE (SE(3)-aligned RMSE)", "ATE [m]"),
    "rpe": ("RPE translation over 1 s", "RPE [m]"),
    "cov": ("Sample covariance norm over time", "||Sigma(t)||_F"),
    "scale": ("Scale factor rho", "rho [-]"),
}
Z95 = 1.959963984540054  # two-sided 95% standard-normal quantile


# ----------------------------------------------------------------------------- data


def experiment_of(setting):
    """The paper's experiment a setting belongs to (indices as in sweep_presets.h)."""
    index, name = setting["index"], setting["name"]
    if 0 <= index <= 9:
        return "noise"
    if 10 <= index <= 19:
        return "noise-inflated"
    if 20 <= index <= 31:
        return "drift"
    if 32 <= index <= 40:
        return "attribution"
    for key in ("attribution", "drift"):
        if key in name:
            return key
    if setting["assumed_sigma_px"] > setting["sigma_px"]:
        return "noise-inflated"
    return "noise"


def setting_label(setting, experiment):
    """A short x-axis label of a setting within its experiment."""
    if experiment in ("noise", "noise-inflated"):
        return "%g" % setting["sigma_px"]
    if experiment == "drift":
        return "%g" % setting["drift_px"]
    return "%g" % (100 * setting["attribution"])


def finite(values):
    """The finite entries of a list that may hold None (JSON null) or NaN."""
    out = [v for v in values if v is not None and math.isfinite(v)]
    return np.asarray(out, dtype=float)


class Cell:
    """The results of one estimator at one setting."""

    def __init__(self, setting, estimator, raw):
        self.setting, self.estimator = setting, estimator
        self.trials = raw["trials"]
        ok = [t for t in self.trials if not t["diverged"]]
        self.diverged = len(self.trials) - len(ok)
        self.values = {
            "ate": finite([t["ate"] for t in ok]),
            "rpe": finite([t["rpe"] for t in ok]),
            "scale": finite([t["scale"] for t in ok]),
            "cov": finite(raw["cov_norm"]),
        }
        self.raw = raw

    def mean(self, metric):
        """Mean of a metric (NaN without values)."""
        v = self.values[metric]
        return float(np.mean(v)) if v.size else float("nan")

    def median(self, metric):
        """Median of a metric (NaN without values)."""
        v = self.values[metric]
        return float(np.median(v)) if v.size else float("nan")

    def nees_in_band(self):
        """Fraction of frames whose average pose NEES lies inside its chi-square 95% band."""
        inside = total = 0
        lo, hi = self.raw["nees_pose_band"]
        for v, a, b in zip(self.raw["nees_pose"], lo, hi):
            if v is None or a is None or b is None:
                continue
            total += 1
            inside += a <= v <= b
        return inside / total if total else float("nan")

    def tail(self):
        """P(ATE > 2 mean ATE) as (k, n) over the trials that did not diverge."""
        ate = self.values["ate"]
        if ate.size == 0:
            return 0, 0
        return int(np.sum(ate > 2 * np.mean(ate))), int(ate.size)


def wilson(k, n):
    """Wilson 95% interval of a proportion k / n."""
    if n == 0:
        return float("nan"), float("nan")
    z2 = Z95 * Z95
    center = (k + z2 / 2) / (n + z2)
    half = Z95 / (n + z2) * math.sqrt(k * (n - k) / n + z2 / 4)
    lower = 0.0 if k == 0 else max(0.0, center - half)  # exact ends, not rounding residue
    upper = 1.0 if k == n else min(1.0, center + half)
    return lower, upper


class Sweep:
    """report_data.json organised by experiment, setting and estimator."""

    def __init__(self, data):
        self.data = data
        self.info = data["sweep"]
        self.estimators = self.info["estimators"]
        known = data["known_estimators"]
        palette = plt.get_cmap("tab10").colors
        order = known + [e for e in self.estimators if e not in known]
        self.colour = {e: palette[i % len(palette)] for i, e in enumerate(order)}
        self.by_experiment = {e: [] for e in EXPERIMENTS}
        for s in data["settings"]:
            s["experiment"] = experiment_of(s)
            s["cells"] = {e: Cell(s, e, s["estimators"][e]) for e in self.estimators}
            self.by_experiment[s["experiment"]].append(s)
        for settings in self.by_experiment.values():
            settings.sort(key=lambda s: (s["assumed_sigma_px"] if s["experiment"] == "drift"
                                         else 0, s["sigma_px"], s["drift_px"], s["attribution"]))
        self.missing = self._missing(known)

    def _missing(self, known):
        """Sentences saying what this sweep lacks."""
        notes = []
        absent = [e for e in known if e not in self.estimators]
        if absent:
            notes.append("Estimators not in this sweep: %s (only %s ran)."
                         % (", ".join(absent), ", ".join(self.estimators)))
        if self.info["num_shards"] > 1:
            notes.append("This folder is shard %d of %d: it holds about 1/%d of the trials; "
                         "merge the shards (viomc merge) for the whole sweep."
                         % (self.info["shard"], self.info["num_shards"],
                            self.info["num_shards"]))
        expected = self.info["trials"]
        if self.info["num_shards"] <= 1:
            for s in self.data["settings"]:
                if s["trials_done"] == 0:
                    notes.append("Setting %s: no trials (no checkpoint); the sweep is incomplete, "
                                 "continue it with viomc sweep ... --resume." % s["name"])
                elif s["trials_done"] < expected:
                    notes.append("Setting %s: %d of %d trials done; the sweep is incomplete."
                                 % (s["name"], s["trials_done"], expected))
        for e in EXPERIMENTS:
            if not self.by_experiment[e]:
                notes.append("Experiment %s: not tested in this sweep." % e)
        return notes

    def cells(self, experiment, estimator):
        """(setting, cell) of an estimator over an experiment's settings, in plot order."""
        return [(s, s["cells"][estimator]) for s in self.by_experiment[experiment]]


# -------------------------------------------------------------------------- figures


def save(fig, out_dir, name, dpi, figures):
    """Writes figures/NAME.png and .svg and records the figure for the pages."""
    base = os.path.join(out_dir, "figures", name)
    fig.savefig(base + ".png", dpi=dpi, bbox_inches="tight")
    fig.savefig(base + ".svg", bbox_inches="tight")
    plt.close(fig)
    figures.append(name)


def box_panel(ax, sweep, settings, metric, experiment):
    """One box per estimator at each setting, side by side, in the paper's style."""
    n = len(sweep.estimators)
    width = 0.8 / n
    for i, est in enumerate(sweep.estimators):
        data = [s["cells"][est].values[metric] for s in settings]
        positions = [k + (i - (n - 1) / 2) * width for k in range(len(settings))]
        keep = [j for j, d in enumerate(data) if d.size]
        if not keep:
            continue
        colour = sweep.colour[est]
        ax.boxplot([data[j] for j in keep], positions=[positions[j] for j in keep],
                   widths=width * 0.85, whis=1.5, showmeans=True, patch_artist=True,
                   manage_ticks=False,
                   boxprops=dict(facecolor=colour + (0.35,), edgecolor=colour),
                   medianprops=dict(color=colour, linewidth=1.6),
                   meanprops=dict(marker="^", markerfacecolor=colour, markeredgecolor="black",
                                  markersize=6),
                   whiskerprops=dict(color=colour), capprops=dict(color=colour),
                   flierprops=dict(marker="o", markersize=3, markerfacecolor="none",
                                   markeredgecolor=colour))
        ax.plot([], [], color=colour, linewidth=6, alpha=0.5, label=est)
    ax.set_xticks(range(len(settings)))
    ax.set_xticklabels([setting_label(s, experiment) for s in settings])
    ax.set_xlim(-0.6, len(settings) - 0.4)
    ax.set_ylabel(METRICS[metric][1])
    ax.grid(axis="y", alpha=0.3)
    xlabel = {"noise": "sigma_p [px]", "noise-inflated": "sigma_p [px]",
              "drift": "sigma_b [px/frame]", "attribution": "eta [%]"}[experiment]
    ax.set_xlabel(xlabel)


LOG_SPAN = 100.0  # a positive metric spanning more than this factor is drawn on a log axis


def vertical_scale(values, metric):
    """(scale, lo, hi) of one vertical axis holding all of values (a 1-d array).

    Linear from 0 (rho: from its minimum) with 5 % padding, unless a positive metric spans more
    than LOG_SPAN (max / smallest positive value): then "log" from min / 1.3 to max * 1.3, so that
    settings whose errors differ by orders of magnitude (pixel noise of 0.25 px against a drift of
    0.5 px per frame) all stay readable on the one scale."""
    lo, hi = float(values.min()), float(values.max())
    positive = values[values > 0]
    if metric != "scale" and positive.size and hi / float(positive.min()) > LOG_SPAN:
        return ("log", float(positive.min()) / 1.3, hi * 1.3)
    pad = 0.05 * (hi - lo if hi > lo else abs(hi) or 1.0)
    return ("linear", 0.0 if metric != "scale" else lo - pad, hi + pad)


def shared_limits(sweep):
    """The same vertical scale per metric for the noise and drift experiments (as the paper)."""
    limits = {}
    for metric in METRICS:
        values = [c.values[metric] for e in ("noise", "noise-inflated", "drift")
                  for s in sweep.by_experiment[e] for c in s["cells"].values()]
        values = np.concatenate(values) if values else np.array([])
        if values.size == 0:
            continue
        limits[metric] = vertical_scale(values, metric)
    return limits


def box_figures(sweep, out_dir, dpi, figures):
    """ATE, RPE, covariance-norm and scale box plots of every experiment present."""
    limits = shared_limits(sweep)
    for experiment in EXPERIMENTS:
        settings = [s for s in sweep.by_experiment[experiment] if s["trials_done"] > 0]
        if experiment == "attribution":
            # As the paper: boxes up to eta = 10 %, the rest is in the mean-versus-eta figure.
            settings = [s for s in settings if s["attribution"] <= 0.1 + 1e-12]
        if not settings:
            continue
        groups = [settings]
        if experiment == "drift":
            assumed = sorted({s["assumed_sigma_px"] for s in settings})
            groups = [[s for s in settings if s["assumed_sigma_px"] == a] for a in assumed]
        for metric, (title, _) in METRICS.items():
            fig, axes = plt.subplots(1, len(groups), figsize=(6.5 * len(groups), 3.6),
                                     squeeze=False, sharey=True)
            for ax, group in zip(axes[0], groups):
                box_panel(ax, sweep, group, metric, experiment)
                if experiment == "drift":
                    ax.set_title("assumed sigma = %g px" % group[0]["assumed_sigma_px"])
                if metric in limits and experiment != "attribution":
                    scale, lo, hi = limits[metric]
                    ax.set_yscale(scale)
                    ax.set_ylim(lo, hi)
                    if scale == "log":
                        ax.set_ylabel(METRICS[metric][1] + ", log scale")
                if metric == "scale":
                    ax.axhline(1.0, color="grey", linewidth=0.8, linestyle=":")
            axes[0][0].legend(loc="upper left", fontsize=8)
            fig.suptitle("%s: %s" % (TITLES[experiment], title), fontsize=11)
            save(fig, out_dir, "%s-%s" % (experiment, metric), dpi, figures)


def fit_exponential(x, y):
    """Least-squares fit of log y = log a + b x; returns (a, b, r2) or None."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (y > 0)
    if ok.sum() < 2:
        return None
    x, ly = x[ok], np.log(y[ok])
    b, log_a = np.polyfit(x, ly, 1)
    residual = ly - (log_a + b * x)
    total = np.sum((ly - ly.mean()) ** 2)
    r2 = 1.0 - np.sum(residual ** 2) / total if total > 0 else 1.0
    return math.exp(log_a), float(b), float(r2)


def attribution_means(sweep, estimator, metric):
    """(eta, mean of metric) over the attribution settings with eta > 0."""
    pairs = [(s["attribution"], c.mean(metric)) for s, c in sweep.cells("attribution", estimator)
             if s["attribution"] > 0]
    pairs = [p for p in pairs if math.isfinite(p[1]) and p[1] > 0]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def attribution_figure(sweep, out_dir, dpi, figures):
    """Mean ATE, RPE, covariance norm and scale against eta, log-log, with exponential fits."""
    if not any(attribution_means(sweep, est, "ate")[0] for est in sweep.estimators):
        return
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    for ax, metric in zip(axes.flat, METRICS):
        for est in sweep.estimators:
            eta, mean = attribution_means(sweep, est, metric)
            if not eta:
                continue
            colour = sweep.colour[est]
            ax.plot(eta, mean, "o", color=colour, label=est)
            fit = fit_exponential(eta, mean)
            if fit:
                a, b, r2 = fit
                grid = np.geomspace(min(eta), max(eta), 100)
                ax.plot(grid, a * np.exp(b * grid), "--", color=colour,
                        label="%s: %.3g exp(%.3g eta), R2 %.2f" % (est, a, b, r2))
        if ax.get_lines():
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.legend(fontsize=7)
        ax.set_xlabel("eta [fraction misattributed]")
        ax.set_ylabel("mean " + METRICS[metric][1])
        ax.set_title(METRICS[metric][0], fontsize=10)
        ax.grid(which="both", alpha=0.3)
    fig.suptitle("Attribution errors: means against eta (eta > 0), log-log axes", fontsize=11)
    fig.tight_layout()
    save(fig, out_dir, "attribution-means", dpi, figures)


CONSISTENCY_REFERENCE = {
    "noise": lambda s: abs(s["sigma_px"] - 1.0),
    "noise-inflated": lambda s: abs(s["sigma_px"] - 1.0),
    "drift": lambda s: (abs(s["assumed_sigma_px"] - 1.0), abs(math.log10(s["drift_px"] / 0.01))),
    "attribution": lambda s: s["attribution"],
}


def consistency_setting(sweep, experiment):
    """The setting whose NEES is shown: the one nearest the experiment's reference point."""
    settings = [s for s in sweep.by_experiment[experiment] if s["trials_done"] > 0]
    return min(settings, key=CONSISTENCY_REFERENCE[experiment]) if settings else None


def consistency_figures(sweep, out_dir, dpi, figures):
    """Average NEES over time with its chi-square 95% band, per estimator."""
    period = sweep.data["frame_period_s"]
    for experiment in EXPERIMENTS:
        setting = consistency_setting(sweep, experiment)
        if setting is None:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
        for ax, kind, dof in ((axes[0], "pose", 6), (axes[1], "state", 9)):
            for est in sweep.estimators:
                raw = setting["cells"][est].raw
                t = np.arange(len(raw["nees_" + kind])) * period
                average = np.array([np.nan if v is None else v for v in raw["nees_" + kind]])
                lo, hi = ([np.nan if v is None else v for v in b] for b in raw["nees_%s_band"
                                                                               % kind])
                colour = sweep.colour[est]
                ax.fill_between(t, lo, hi, color=colour, alpha=0.15, linewidth=0)
                ax.plot(t, average, color=colour, linewidth=1.0, label="%s average NEES" % est)
            ax.axhline(dof, color="black", linewidth=0.8, linestyle=":",
                       label="dimension %d" % dof)
            if any(line.get_ydata().size and np.nanmax(line.get_ydata()) > 0
                   for line in ax.get_lines()):
                ax.set_yscale("log")
                ax.set_ylim(bottom=dof / 30)  # the first frames start near zero error
            ax.set_xlabel("t [s]")
            ax.set_ylabel("average NEES (%d-dof %s)" % (dof, kind))
            ax.grid(which="both", alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
        fig.suptitle("Consistency at %s: average NEES with the chi-square 95%% band of the "
                     "average of the trials (shaded)" % setting["name"], fontsize=10)
        fig.tight_layout()
        save(fig, out_dir, "%s-nees" % experiment, dpi, figures)


def trajectory_figure(sweep, out_dir, dpi, figures):
    """The paper's first figure: the 3D path and the body-frame inputs."""
    traj = sweep.data["trajectory"]
    t = np.array(traj["t"])
    T, alpha, omega = (np.array(traj[k]) for k in ("T_sb", "alpha_b", "omega_b"))
    fig = plt.figure(figsize=(12, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(T[:, 0], T[:, 1], T[:, 2], linewidth=0.8)
    ax.scatter(*T[0], color="green", label="start")
    ax.scatter(*T[-1], color="red", label="end")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("ground-truth translation T_sb (%.1f m over %g s)"
                 % (traj["path_length_m"], traj["duration_s"]), fontsize=10)
    ax.legend(fontsize=8)
    for row, (values, label) in enumerate(((alpha, "alpha_b [m/s^2]"),
                                           (omega, "omega_b [rad/s]"))):
        axi = fig.add_subplot(2, 2, 2 * row + 2)
        for k, axis in enumerate("xyz"):
            axi.plot(t, values[:, k], linewidth=0.8, label=axis)
        axi.set_ylabel(label)
        axi.grid(alpha=0.3)
        axi.legend(fontsize=7, loc="upper right", ncol=3)
        if row == 1:
            axi.set_xlabel("t [s]")
        else:
            axi.set_title("body-frame inputs: linear acceleration, angular velocity", fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "trajectory", dpi, figures)


# ------------------------------------------------------------------------- findings


NOT_TESTED = "not tested in this sweep"


def fmt(x, digits=4):
    """A number for tables; n/a for NaN."""
    return "n/a" if x is None or not math.isfinite(x) else "%.*g" % (digits, x)


def settings_where(sweep, experiment, predicate):
    """The settings of an experiment that satisfy predicate and have trials."""
    return [s for s in sweep.by_experiment[experiment] if predicate(s) and s["trials_done"] > 0]


def find_noise_growth(sweep, est):
    """Mean and median ATE rise at every step of sigma_p >= 0.5 (assumed = sigma_p)."""
    settings = settings_where(sweep, "noise", lambda s: s["sigma_px"] >= 0.5 - 1e-9)
    if len(settings) < 2:
        return None, NOT_TESTED + " (needs two noise settings with sigma_p >= 0.5)"
    means = [s["cells"][est].mean("ate") for s in settings]
    medians = [s["cells"][est].median("ate") for s in settings]
    steps = len(means) - 1
    up_mean = sum(b > a for a, b in zip(means, means[1:]))
    up_median = sum(b > a for a, b in zip(medians, medians[1:]))
    held = up_mean == steps and up_median == steps
    detail = "; ".join("sigma_p %g: mean %s, median %s m" % (s["sigma_px"], fmt(m), fmt(d))
                       for s, m, d in zip(settings, means, medians))
    return held, ("mean ATE rises in %d of %d steps, median in %d of %d (%s)"
                  % (up_mean, steps, up_median, steps, detail))


def find_anomaly(sweep, est, experiment):
    """Whether ATE at sigma_p = 0.25 exceeds ATE at 0.5 in an experiment."""
    low = settings_where(sweep, experiment, lambda s: abs(s["sigma_px"] - 0.25) < 1e-9)
    mid = settings_where(sweep, experiment, lambda s: abs(s["sigma_px"] - 0.5) < 1e-9)
    if not low or not mid:
        return None
    a, b = low[0]["cells"][est], mid[0]["cells"][est]
    return a.mean("ate"), b.mean("ate"), a.mean("scale"), b.mean("scale")


def find_anomaly_claims(sweep, est):
    """The sigma_p = 0.25 anomaly and whether the inflated preset removes it."""
    plain, inflated = find_anomaly(sweep, est, "noise"), find_anomaly(sweep, est, "noise-inflated")
    out = []
    if plain is None:
        out.append((None, NOT_TESTED + " (needs sigma_p 0.25 and 0.5 in the noise experiment)"))
    else:
        out.append((plain[0] > plain[1], "anomaly with assumed = sigma_p: mean ATE %s m at "
                    "0.25 vs %s m at 0.5 (mean rho %s vs %s)"
                    % tuple(fmt(v) for v in plain)))
    if inflated is None:
        out.append((None, NOT_TESTED + " (needs sigma_p 0.25 and 0.5 in noise-inflated)"))
    else:
        out.append((inflated[0] < inflated[1], "with assumed = sigma_p + 0.25: mean ATE %s m at "
                    "0.25 vs %s m at 0.5 (mean rho %s vs %s)"
                    % tuple(fmt(v) for v in inflated)))
    return out


def find_drift(sweep, est):
    """Drift raises error and scale bias: largest vs smallest sigma_b at each assumed sigma.

    A clean setting (no noise, drift or attribution; the attribution experiment's eta = 0) with
    the same assumed sigma counts as sigma_b = 0.
    """
    settings = settings_where(sweep, "drift", lambda s: True)
    clean = [s for s in sweep.data["settings"] if s["trials_done"] > 0 and s["sigma_px"] == 0
             and s["drift_px"] == 0 and s["attribution"] == 0]
    groups = {}
    for s in settings:
        groups.setdefault(s["assumed_sigma_px"], []).append(s)
    for s in clean:
        if s["assumed_sigma_px"] in groups:
            groups[s["assumed_sigma_px"]].append(s)
    parts, verdicts = [], []
    for assumed, group in sorted(groups.items()):
        if len(group) < 2:
            parts.append("assumed %g: one drift level only" % assumed)
            continue
        group.sort(key=lambda s: s["drift_px"])
        lo, hi = group[0]["cells"][est], group[-1]["cells"][est]
        bias_lo, bias_hi = abs(lo.mean("scale") - 1), abs(hi.mean("scale") - 1)
        ok = hi.mean("ate") > lo.mean("ate") and bias_hi > bias_lo
        verdicts.append(ok)
        parts.append("assumed %g: sigma_b %g -> %g, mean ATE %s -> %s m, |mean rho - 1| %s -> %s"
                     % (assumed, group[0]["drift_px"], group[-1]["drift_px"],
                        fmt(lo.mean("ate")), fmt(hi.mean("ate")), fmt(bias_lo), fmt(bias_hi)))
    if not verdicts:
        return None, NOT_TESTED + " (needs two drift levels at one assumed sigma)" + (
            ": " + "; ".join(parts) if parts else "")
    return all(verdicts), "; ".join(parts)


def growth(sweep, est, experiment, key):
    """Mean ATE at the largest corruption over that at the smallest, in one experiment."""
    settings = sorted(settings_where(sweep, experiment, lambda s: True), key=lambda s: s[key])
    if len(settings) < 2 or settings[0][key] == settings[-1][key]:
        return None
    first, last = settings[0]["cells"][est].mean("ate"), settings[-1]["cells"][est].mean("ate")
    return last / first if first > 0 else float("nan")


def find_attribution(sweep, est):
    """Attribution degrades fastest: exponential fit and growth ratio against the others."""
    eta, mean = attribution_means(sweep, est, "ate")
    fit = fit_exponential(eta, mean)
    ratio = growth(sweep, est, "attribution", "attribution")
    if fit is None or ratio is None:
        return None, NOT_TESTED + " (needs two attribution settings with eta > 0)"
    a, b, r2 = fit
    others = {e: growth(sweep, est, e, k) for e, k in (("noise", "sigma_px"),
                                                      ("drift", "drift_px"))}
    others = {e: g for e, g in others.items() if g is not None and math.isfinite(g)}
    worst = {e: max((c.mean("ate") for s in settings_where(sweep, e, lambda s: True)
                     for c in [s["cells"][est]] if math.isfinite(c.mean("ate"))), default=None)
             for e in ("attribution", "noise", "noise-inflated", "drift")}
    rivals = {e: w for e, w in worst.items() if e != "attribution" and w is not None}
    held = b > 0 and worst["attribution"] is not None and all(
        worst["attribution"] > w for w in rivals.values())
    text = ("mean ATE ~ %.3g exp(%.3g eta) (R2 %.2f over %d settings with eta > 0), x%s from the "
            "smallest to the largest eta" % (a, b, r2, len(eta), fmt(ratio, 3)))
    if others:
        text += " (x%s over the noise range, x%s over the drift range)" % (
            fmt(others.get("noise", float("nan")), 3), fmt(others.get("drift", float("nan")), 3))
    if rivals:
        text += "; worst mean ATE %s m under attribution against %s" % (
            fmt(worst["attribution"]),
            ", ".join("%s m under %s" % (fmt(w), e) for e, w in rivals.items()))
    else:
        text += " (noise and drift not tested in this sweep, so only the fit is checked)"
    return held, text


def find_tail(sweep, est):
    """P(ATE > 2 x mean) over the noise and drift settings, pooled, against 1 in 100."""
    k = n = settings = above = 0
    for experiment in ("noise", "noise-inflated", "drift"):
        for s in sweep.by_experiment[experiment]:
            kk, nn = s["cells"][est].tail()
            k, n = k + kk, n + nn
            if nn:
                settings += 1
                above += kk / nn > 0.01
    if n == 0:
        return None, NOT_TESTED + " (no noise or drift trials)"
    lo, hi = wilson(k, n)
    return k / n > 0.01, ("pooled over %d noise and drift settings: %d/%d = %s, 95%% Wilson "
                          "[%s, %s]%s; above 1/100 in %d of the %d settings (per setting: the "
                          "tables)" % (settings, k, n, fmt(k / n, 3), fmt(lo, 3), fmt(hi, 3),
                                       "; the lower bound exceeds 0.01" if lo > 0.01
                                       else "; the lower bound does not exceed 0.01",
                                       above, settings))


def findings(sweep):
    """[(claim, [(estimator, held or None, numbers)])] for the paper's claims."""
    claims = [("Error grows with sigma_p for assumed = sigma_p >= 0.5", find_noise_growth),
              ("The sigma_p = 0.25 anomaly (assumed = sigma_p)",
               lambda sw, e: find_anomaly_claims(sw, e)[0]),
              ("The inflated assumed sigma (sigma_p + 0.25) removes the anomaly",
               lambda sw, e: find_anomaly_claims(sw, e)[1]),
              ("Drift raises error and scale bias", find_drift),
              ("Attribution errors degrade fastest: exponential in eta and the largest errors",
               find_attribution),
              ("P(ATE > 2 x mean ATE) exceeds 1 in 100", find_tail)]
    return [(claim, [(est,) + tuple(check(sweep, est)) for est in sweep.estimators])
            for claim, check in claims]


def verdict(held):
    """The words for a finding's outcome."""
    return {True: "held", False: "not held", None: NOT_TESTED}[held]


# --------------------------------------------------------------------------- tables


def experiment_table(sweep, experiment):
    """Header and rows of an experiment's table. "cov norm": ||Sigma(t)||_F over the frames;
    "NEES in band": fraction of frames whose average pose NEES is inside its 95% band."""
    header = ["setting", "assumed px", "estimator", "trials", "diverged", "ATE median [m]",
              "ATE mean [m]", "RPE median [m]", "RPE mean [m]", "cov norm median",
              "cov norm mean", "rho median", "rho mean", "NEES in band", "P(ATE > 2 mean)"]
    rows = []
    for s in sweep.by_experiment[experiment]:
        for est in sweep.estimators:
            c = s["cells"][est]
            k, n = c.tail()
            lo, hi = wilson(k, n)
            rows.append([s["name"], "%g" % s["assumed_sigma_px"], est,
                         "%d/%d" % (len(c.trials), sweep.info["trials"]), str(c.diverged),
                         fmt(c.median("ate")), fmt(c.mean("ate")), fmt(c.median("rpe")),
                         fmt(c.mean("rpe")), fmt(c.median("cov")), fmt(c.mean("cov")),
                         fmt(c.median("scale")), fmt(c.mean("scale")), fmt(c.nees_in_band(), 2),
                         "%d/%d [%s, %s]" % (k, n, fmt(lo, 2), fmt(hi, 2)) if n else "n/a"])
    return header, rows


def benchmark_table(sweep):
    """Per estimator: wall time per frame and per trial, real-time factor, divergences."""
    header = ["estimator", "trials", "ms/frame median", "ms/frame p90", "s/trial median",
              "s/trial p90", "real-time factor (median)", "diverged"]
    period = sweep.data["frame_period_s"]
    rows = []
    for est in sweep.estimators:
        trials = [t for s in sweep.data["settings"] for t in s["cells"][est].trials]
        wall = np.array([t["wall_time_s"] for t in trials], float)
        frames = np.array([t["frames"] for t in trials], float)
        ok = (wall > 0) & (frames > 0)
        if not ok.any():
            rows.append([est, str(len(trials))] + ["n/a"] * 5 + ["0"])
            continue
        per_frame = 1e3 * wall[ok] / frames[ok]
        realtime = frames[ok] * period / wall[ok]
        rows.append([est, str(len(trials)), fmt(np.median(per_frame), 3),
                     fmt(np.percentile(per_frame, 90), 3), fmt(np.median(wall[ok]), 3),
                     fmt(np.percentile(wall[ok], 90), 3), fmt(np.median(realtime), 3),
                     str(sum(t["diverged"] for t in trials))])
    return header, rows


def configuration_rows(sweep):
    """(option, value) rows describing the run."""
    info = sweep.info
    rows = [["preset", info["preset"]], ["estimators", ", ".join(info["estimators"])],
            ["trials per setting", str(info["trials"])], ["seed", str(info["seed"])],
            ["world seed", str(info["world_seed"])],
            ["duration [s]", info["configuration"].get("duration", "?")],
            ["program", "viomc %s (%s)" % (info["version"], info["git_commit"] or "commit unknown")],
            ["sweep folder", info["folder"]]]
    if info["num_shards"] > 1:
        rows.append(["shard", "%d of %d" % (info["shard"], info["num_shards"])])
    traj = sweep.data["trajectory"]
    rows.append(["path length [m]", fmt(traj["path_length_m"])])
    return rows


# ---------------------------------------------------------------------------- pages


def html_table(header, rows):
    """An HTML table of text cells (escaped)."""
    head = "".join("<th>%s</th>" % html.escape(h) for h in header)
    body = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(c) for c in r)
                   for r in rows)
    return "<table><thead><tr>%s</tr></thead><tbody>%s</tbody></table>\n" % (head, body)


def md_table(header, rows):
    """A Markdown table of text cells."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def figure_html(name, caption):
    """A figure's PNG with its caption and a link to its SVG."""
    return ('<figure><img src="figures/%s.png" alt="%s"><figcaption>%s '
            '(<a href="figures/%s.svg">SVG</a>)</figcaption></figure>\n'
            % (name, html.escape(caption), html.escape(caption), name))


CSS = """body{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.85em}
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}th{background:#eee}
td:nth-child(-n+3){text-align:left}img{width:100%}
figure{display:inline-block;vertical-align:top;width:48%;margin:0.5em 0.5%}
.held{color:#060;font-weight:bold}.not-held{color:#a00;font-weight:bold}
.untested{color:#666;font-style:italic}.missing{background:#fff4d6;padding:0.5em 1em}"""


def write_pages(sweep, figures, out_dir):
    """index.html and report.md."""
    checked = findings(sweep)
    h = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>viomc report: %s</title>"
         "<style>%s</style></head><body>" % (html.escape(sweep.info["preset"]), CSS),
         "<h1>viomc report: preset %s</h1>" % html.escape(sweep.info["preset"])]
    md = ["# viomc report: preset %s\n" % sweep.info["preset"]]
    h.append("<h2 id='configuration'>Configuration</h2>")
    h.append(html_table(["option", "value"], configuration_rows(sweep)))
    md += ["## Configuration\n", md_table(["option", "value"], configuration_rows(sweep))]
    if sweep.missing:
        h.append("<div class='missing' id='missing'><h2>What is missing</h2><ul>%s</ul></div>"
                 % "".join("<li>%s</li>" % html.escape(m) for m in sweep.missing))
        md += ["## What is missing\n"] + ["- %s" % m for m in sweep.missing] + [""]

    h.append("<h2 id='findings'>Findings</h2><p>The paper's claims checked on this sweep, per "
             "estimator (ATE: SE(3)-aligned RMSE; diverged trials left out of the means).</p><ul>")
    md.append("## Findings\n")
    for claim, results in checked:
        h.append("<li><b>%s</b><ul>" % html.escape(claim))
        md.append("- **%s**" % claim)
        for est, held, numbers in results:
            css = {True: "held", False: "not-held", None: "untested"}[held]
            if held is None and numbers.startswith(NOT_TESTED):
                numbers = numbers[len(NOT_TESTED):].strip(" :") or "-"
            h.append("<li>%s: <span class='%s'>%s</span> &mdash; %s</li>"
                     % (html.escape(est), css, verdict(held), html.escape(numbers)))
            md.append("  - %s: **%s** — %s" % (est, verdict(held), numbers))
        h.append("</ul></li>")
    h.append("</ul>")
    md.append("")

    h.append("<h2 id='trajectory'>The trajectory</h2>")
    if "trajectory" in figures:
        h.append(figure_html("trajectory", "Ground-truth path of the sweep's world and its "
                             "body-frame inputs."))
    md += ["## Figures\n", "See index.html; the figures are in figures/ (PNG and SVG).\n"]
    for experiment in EXPERIMENTS:
        h.append("<h2 id='%s'>%s</h2>" % (experiment, html.escape(TITLES[experiment])))
        md.append("## %s\n" % TITLES[experiment])
        if not sweep.by_experiment[experiment]:
            h.append("<p class='untested'>%s.</p>" % NOT_TESTED)
            md.append("%s.\n" % NOT_TESTED)
            continue
        header, rows = experiment_table(sweep, experiment)
        h.append(html_table(header, rows))
        md.append(md_table(header, rows))
        note = ("ATE: SE(3)-aligned RMSE; RPE: translation over 1 s; cov norm: ||Sigma(t)||_F "
                "over the frames; rho: scale factor; NEES in band: fraction of frames whose "
                "average pose NEES is inside its chi-square 95% band; P(ATE > 2 mean) with its "
                "95% Wilson interval. Diverged trials are counted, not plotted.")
        h.append("<p>%s</p>" % html.escape(note))
        md.append(note + "\n")
        for metric, (title, _) in METRICS.items():
            name = "%s-%s" % (experiment, metric)
            if name in figures:
                h.append(figure_html(name, "%s: %s. Boxes Q1-Q3, median line, mean triangle, "
                                     "whiskers 1.5 IQR, fliers; one box per estimator."
                                     % (TITLES[experiment], title)))
        if experiment == "attribution" and "attribution-means" in figures:
            h.append(figure_html("attribution-means", "Means against eta on log-log axes with "
                                 "a fitted exponential per estimator."))
        if "%s-nees" % experiment in figures:
            h.append(figure_html("%s-nees" % experiment, "Average NEES over time and its "
                                 "chi-square 95% band."))

    header, rows = benchmark_table(sweep)
    h.append("<h2 id='benchmark'>Benchmark</h2><p>Wall time of each estimator per trial (from "
             "the trials' timings; not deterministic). Real-time factor = simulated time / wall "
             "time.</p>" + html_table(header, rows))
    md += ["## Benchmark\n", md_table(header, rows)]
    # A self-check for browsers and headless tests: how many figures decoded after load.
    h.append("<p id='figures-loaded'></p><script>window.addEventListener('load', function () {"
             "var images = document.images, ok = 0;"
             "for (var i = 0; i < images.length; i++) {"
             "if (images[i].complete && images[i].naturalWidth > 0) ok++; }"
             "var p = document.getElementById('figures-loaded');"
             "p.setAttribute('data-loaded', ok); p.setAttribute('data-total', images.length);"
             "p.textContent = ok + ' of ' + images.length + ' figures loaded'; });</script>")
    h.append("</body></html>\n")
    with open(os.path.join(out_dir, "index.html"), "w") as f:
        f.write("\n".join(h))
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write("\n".join(md))


def main():
    """Command line: --data report_data.json --out REPORT_DIR [--dpi 200]."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", required=True, help="report_data.json from viomc report")
    parser.add_argument("--out", required=True, help="the report folder")
    parser.add_argument("--dpi", type=int, default=200, help="PNG resolution")
    args = parser.parse_args()
    with open(args.data) as f:
        sweep = Sweep(json.load(f))
    os.makedirs(os.path.join(args.out, "figures"), exist_ok=True)
    plt.rcParams.update({"font.size": 9, "svg.hashsalt": "viomc", "svg.fonttype": "none"})
    figures = []
    trajectory_figure(sweep, args.out, args.dpi, figures)
    box_figures(sweep, args.out, args.dpi, figures)
    attribution_figure(sweep, args.out, args.dpi, figures)
    consistency_figures(sweep, args.out, args.dpi, figures)
    write_pages(sweep, figures, args.out)


if __name__ == "__main__":
    main()
