"""The report's figures: figures/NAME.png and .svg, each name recorded for the pages."""

import collections
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from .data import ATE, COV_NORM, EXPERIMENTS, RPE, SCALE, TITLES, fit_exponential  # noqa: E402
from .data import ATTAINABLE, setting_label  # noqa: E402

# A box-plotted quantity: figure names end in "-" + figure; values is the Cell.values key.
Plotted = collections.namedtuple("Plotted", "figure values title label")
PLOTTED = [
    Plotted("ate", ATE, "ATE (SE(3)-aligned RMSE)", "ATE [m]"),
    Plotted("rpe", RPE, "RPE translation over 1 s", "RPE [m]"),
    Plotted("cov", COV_NORM, "Sample covariance norm over time", "||Sigma(t)||_F"),
    Plotted("scale", SCALE, "Scale factor rho", "rho [-]"),
]


def save(fig, out_dir, name, dpi, figures):
    """Writes figures/NAME.png and .svg and records the figure for the pages."""
    base = os.path.join(out_dir, "figures", name)
    fig.savefig(base + ".png", dpi=dpi, bbox_inches="tight")
    fig.savefig(base + ".svg", bbox_inches="tight")
    plt.close(fig)
    figures.append(name)


def box_panel(ax, sweep, settings, plotted, experiment):
    """One box per estimator at each setting, side by side, in the paper's style."""
    n = len(sweep.estimators)
    width = 0.8 / n
    for i, est in enumerate(sweep.estimators):
        data = [s["cells"][est].values[plotted.values] for s in settings]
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
    ax.set_ylabel(plotted.label)
    ax.grid(axis="y", alpha=0.3)
    xlabel = {"noise": "sigma_p [px]", "noise-inflated": "sigma_p [px]",
              "drift": "sigma_b [px/frame]", "attribution": "eta [%]"}[experiment]
    ax.set_xlabel(xlabel)


LOG_SPAN = 100.0  # a positive metric spanning more than this factor is drawn on a log axis


def vertical_scale(values, metric):
    """(scale, lo, hi) of one vertical axis holding all of values (a 1-d array).

    Linear from 0 (rho, metric SCALE: from its minimum) with 5 % padding, unless a positive metric
    spans more than LOG_SPAN (max / smallest positive value): then "log" from min / 1.3 to
    max * 1.3, so that settings whose errors differ by orders of magnitude (pixel noise of 0.25 px
    against a drift of 0.5 px per frame) all stay readable on the one scale."""
    lo, hi = float(values.min()), float(values.max())
    positive = values[values > 0]
    if metric != SCALE and positive.size and hi / float(positive.min()) > LOG_SPAN:
        return ("log", float(positive.min()) / 1.3, hi * 1.3)
    pad = 0.05 * (hi - lo if hi > lo else abs(hi) or 1.0)
    return ("linear", 0.0 if metric != SCALE else lo - pad, hi + pad)


def shared_limits(sweep):
    """The same vertical scale per metric for the noise and drift experiments (as the paper)."""
    limits = {}
    for plotted in PLOTTED:
        values = [c.values[plotted.values] for e in ("noise", "noise-inflated", "drift")
                  for s in sweep.by_experiment[e] for c in s["cells"].values()]
        values = np.concatenate(values) if values else np.array([])
        if values.size == 0:
            continue
        limits[plotted.values] = vertical_scale(values, plotted.values)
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
        for plotted in PLOTTED:
            fig, axes = plt.subplots(1, len(groups), figsize=(6.5 * len(groups), 3.6),
                                     squeeze=False, sharey=True)
            for ax, group in zip(axes[0], groups):
                box_panel(ax, sweep, group, plotted, experiment)
                if experiment == "drift":
                    ax.set_title("assumed sigma = %g px" % group[0]["assumed_sigma_px"])
                if plotted.values in limits and experiment != "attribution":
                    scale, lo, hi = limits[plotted.values]
                    ax.set_yscale(scale)
                    ax.set_ylim(lo, hi)
                    if scale == "log":
                        ax.set_ylabel(plotted.label + ", log scale")
                if plotted.values == SCALE:
                    ax.axhline(1.0, color="grey", linewidth=0.8, linestyle=":")
            axes[0][0].legend(loc="upper left", fontsize=8)
            fig.suptitle("%s: %s" % (TITLES[experiment], plotted.title), fontsize=11)
            save(fig, out_dir, "%s-%s" % (experiment, plotted.figure), dpi, figures)


def attribution_figure(sweep, out_dir, dpi, figures):
    """Mean ATE, RPE, covariance norm and scale against eta, log-log, with exponential fits."""
    if not any(sweep.attribution_means(est, ATE)[0] for est in sweep.estimators):
        return
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    for ax, plotted in zip(axes.flat, PLOTTED):
        for est in sweep.estimators:
            eta, mean = sweep.attribution_means(est, plotted.values)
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
        ax.set_ylabel("mean " + plotted.label)
        ax.set_title(plotted.title, fontsize=10)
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


# The NEES blocks of the per-trial metrics: (metric, title, dimension).
NEES_BLOCKS = [
    ("nees_pose_mean", "pose", 6),
    ("nees_roll_pitch_mean", "roll/pitch", 2),
    ("nees_yaw_mean", "yaw", 1),
    ("nees_position_mean", "position", 3),
    ("nees_velocity_mean", "velocity", 3),
]


def nees_block_figures(sweep, out_dir, dpi, figures):
    """Per setting, the mean over trials of each NEES block's per-trial mean, with the chi-square
    95% band of an average of that many chi-square(dimension) values (shaded, per estimator)."""
    names = {m["name"] for m in sweep.data["metrics"]}
    if not all(metric in names for metric, _, _ in NEES_BLOCKS):
        return
    for experiment in EXPERIMENTS:
        settings = [s for s in sweep.by_experiment[experiment] if s["trials_done"] > 0]
        if not settings:
            continue
        fig, axes = plt.subplots(1, len(NEES_BLOCKS), figsize=(3.2 * len(NEES_BLOCKS), 3.4))
        x = np.arange(len(settings))
        for ax, (metric, title, dof) in zip(axes, NEES_BLOCKS):
            for i, est in enumerate(sweep.estimators):
                colour = sweep.colour[est]
                cells = [s["cells"][est] for s in settings]
                bands = [c.raw.get("nees_block_bands", {}).get(str(dof), [None, None])
                         for c in cells]
                lo = [np.nan if b[0] is None else b[0] for b in bands]
                hi = [np.nan if b[1] is None else b[1] for b in bands]
                ax.fill_between(x, lo, hi, color=colour, alpha=0.15, linewidth=0, step="mid")
                ax.plot(x, [c.mean(metric) for c in cells], "o-", color=colour, markersize=4,
                        linewidth=0.8, label=est)
            ax.axhline(dof, color="black", linewidth=0.8, linestyle=":")
            if any(np.nanmax(line.get_ydata()) > 0 for line in ax.get_lines()
                   if np.size(line.get_ydata()) and np.any(np.isfinite(line.get_ydata()))):
                ax.set_yscale("log")
            ax.set_xticks(x)
            ax.set_xticklabels([setting_label(s, experiment) for s in settings], rotation=60,
                               fontsize=7)
            ax.set_title("%s NEES (%d dof)" % (title, dof), fontsize=9)
            ax.grid(which="both", alpha=0.3)
        axes[0].legend(fontsize=7, loc="upper left")
        fig.suptitle("%s: mean NEES per block over the trials, with the chi-square 95%% band "
                     "of an average of that many trials (shaded; dotted: the dimension)"
                     % TITLES[experiment], fontsize=10)
        fig.tight_layout()
        save(fig, out_dir, "%s-nees-blocks" % experiment, dpi, figures)


def efficiency_figure(sweep, out_dir, dpi, figures):
    """Efficiency against the Cramer-Rao bound over sigma_p, per estimator and block (position,
    rotation, pose): noise solid, noise-inflated dashed, the attained bound dotted at 1."""
    settings = sweep.bounded_settings()
    if not settings:
        return
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    drawn = False
    for ax, block in zip(axes, ("position", "rotation", "pose")):
        for est in sweep.estimators:
            for experiment, style in (("noise", "o-"), ("noise-inflated", "s--")):
                points = [(s["sigma_px"], s["cells"][est].efficiency()) for s in settings
                          if s["experiment"] == experiment]
                points = [(x, e[block]) for x, e in points if e is not None]
                if not points:
                    continue
                drawn = True
                x, y = zip(*points)
                ax.plot(x, y, style, color=sweep.colour[est], markersize=4, linewidth=1.0,
                        label="%s (%s)" % (est, experiment))
        ax.axhline(1.0, color="black", linewidth=0.8, linestyle=":")
        values = [v for line in ax.get_lines() for v in line.get_ydata() if v > 0]
        if values and max(values) / min(values) > 10:
            ax.set_yscale("log")
            # Ratios near 1: label the minor ticks too (a log axis labels only decades).
            ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.set_xlabel("sigma_p [px]")
        ax.set_ylabel("%s efficiency (sample / bound)" % block)
        ax.grid(which="both", alpha=0.3)
    if not drawn:
        plt.close(fig)
        return
    axes[0].legend(fontsize=7, loc="upper left")
    fig.suptitle("Efficiency against the Cramer-Rao bound: trace of the mean sample second moment "
                 "over that of the bound (filtering bound for causal estimators, smoothing for "
                 "%s)" % ATTAINABLE, fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "efficiency", dpi, figures)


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


def write_figures(sweep, out_dir, dpi):
    """Every figure of the sweep into OUT_DIR/figures/; their names, in page order."""
    os.makedirs(os.path.join(out_dir, "figures"), exist_ok=True)
    plt.rcParams.update({"font.size": 9, "svg.hashsalt": "viomc", "svg.fonttype": "none"})
    figures = []
    trajectory_figure(sweep, out_dir, dpi, figures)
    box_figures(sweep, out_dir, dpi, figures)
    attribution_figure(sweep, out_dir, dpi, figures)
    consistency_figures(sweep, out_dir, dpi, figures)
    nees_block_figures(sweep, out_dir, dpi, figures)
    efficiency_figure(sweep, out_dir, dpi, figures)
    return figures
