"""report_data.json read and organised: the sweep, its settings and cells, their statistics.

The per-trial metrics are the ones report_data.json lists in data["metrics"] (the trials.csv
columns, in that order, each with its unit, a brief and whether it counts something); nothing
here hard-codes that list. The figures and findings that are about particular metrics name them
by their trials.csv names below and declare them in REQUIRED_METRICS, which the sweep checks
when it is read, so that a report_data.json without one of them fails with a clear message
before anything is drawn.
"""

import math

import numpy as np
from matplotlib import colormaps

EXPERIMENTS = ["noise", "noise-inflated", "drift", "attribution"]
TITLES = {
    "noise": "Gaussian noise, assumed sigma = sigma_p",
    "noise-inflated": "Gaussian noise, assumed sigma = sigma_p + 0.25",
    "drift": "Drift (no white noise)",
    "attribution": "Attribution errors (no white noise, assumed sigma = 0.5 px)",
}
Z95 = 1.959963984540054  # two-sided 95% standard-normal quantile

# The metrics the report reads by name (trials.csv column names) and what needs each.
ATE = "ate_se3_rmse"
RPE = "rpe_trans_rmse"
SCALE = "scale_factor"
FRAMES = "frames"
REQUIRED_METRICS = {
    ATE: "the ATE box plots, the tables and every finding",
    RPE: "the RPE box plots and the tables",
    SCALE: "the scale-factor box plots, the tables and the anomaly and drift findings",
    FRAMES: "the benchmark's time per frame",
}
# A cell's per-frame series of the sample-covariance norm ||Sigma(t)||_F: it is not a trial
# metric, but the figures treat it as one (box plots of its values over the frames).
COV_NORM = "cov_norm"
# The full-batch smoother: the ATE the data allow, shown as "attainable" next to each
# estimator's (docs/batch.md).
ATTAINABLE = "batch"
# What the Cramer-Rao bound leaves out, per experiment without one (docs/batch.md).
NOT_BOUNDED = {
    "drift": "no Cramer-Rao bound: the bound's model has white pixel noise only, and a track's "
             "drifting bias is not in it (no efficiency for these settings)",
    "attribution": "no Cramer-Rao bound: the bound's model assumes every pixel belongs to its "
                   "track, so misattributed measurements are not in it (no efficiency for these "
                   "settings)",
}


class ReportDataError(ValueError):
    """report_data.json lacks something the report needs; the message says what."""


def experiment_of(setting):
    """The paper's experiment a setting belongs to, as the sweep's manifest names it."""
    experiment = setting.get("experiment")
    if experiment not in EXPERIMENTS:
        raise ReportDataError(
            "report_data.json: setting %s has experiment %s; expected one of %s"
            % (setting.get("name", "?"), "none" if experiment is None else "'%s'" % experiment,
               ", ".join(EXPERIMENTS)))
    return experiment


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


def metric_list(data):
    """data["metrics"], checked: each entry's keys, no name twice, REQUIRED_METRICS present."""
    metrics = data.get("metrics")
    if not isinstance(metrics, list):
        raise ReportDataError("report_data.json: no \"metrics\" list (the per-trial metric "
                              "columns); it is written by viomc report")
    names = []
    for m in metrics:
        absent = [k for k in ("name", "unit", "brief", "integer") if k not in m]
        if absent:
            raise ReportDataError("report_data.json: metric %s lacks %s"
                                  % (m.get("name", m), ", ".join(absent)))
        if m["name"] in names:
            raise ReportDataError("report_data.json: metric name '%s' used twice" % m["name"])
        if m["name"] == COV_NORM:
            raise ReportDataError("report_data.json: a metric is named '%s', the name of a "
                                  "cell's per-frame covariance norms" % COV_NORM)
        names.append(m["name"])
    for name, needed_by in REQUIRED_METRICS.items():
        if name not in names:
            raise ReportDataError(
                "report_data.json: the metric '%s' is missing from \"metrics\" (needed by %s); "
                "the metrics present are: %s" % (name, needed_by, ", ".join(names) or "none"))
    return metrics


class Cell:
    """The results of one estimator at one setting."""

    def __init__(self, setting, estimator, raw, metrics):
        self.setting, self.estimator = setting, estimator
        self.trials = raw["trials"]
        ok = [t for t in self.trials if not t["diverged"]]
        self.diverged = len(self.trials) - len(ok)
        self.values = {}
        for m in metrics:
            name = m["name"]
            lacking = [t["trial"] for t in self.trials if name not in t]
            if lacking:
                raise ReportDataError(
                    "report_data.json: setting %s, estimator %s: trial %d has no '%s', which "
                    "\"metrics\" lists" % (setting["name"], estimator, lacking[0], name))
            self.values[name] = finite([t[name] for t in ok])
        self.values[COV_NORM] = finite(raw["cov_norm"])
        self.raw = raw

    def efficiency(self):
        """Efficiency against the setting's Cramer-Rao bound (docs/design.md section 6.2), or None
        when the setting has no bound or no trial reached a frame of it.

        Over the frames k of the bound this estimator is held to (bound_kind: "filtering", the
        bound's time grid, for causal estimators; "smoothing", every frame, for the batch) that at
        least one trial reached, per block b (rotation, position; pose = both):
            efficiency_b = sum_k tr M_b(k) / sum_k tr B_b(k)
        with M(k) = S(k) / N(k) the sample second moment of the error over the N(k) trials at k
        and B(k) the bound: the trace of the mean sample second moment over that of the mean
        bound, 1 for an estimator that attains the bound. Returns a dict with kind, frames, the
        three efficiencies and the RMS error and bound per block (sqrt of the mean traces)."""
        bound = self.setting.get("bound")
        if not bound:
            return None
        kind = self.raw["bound_kind"]
        b = bound[kind]
        m = {"rotation": self.raw["second_moment_trace_rot"],
             "position": self.raw["second_moment_trace_pos"]}
        sample = {"rotation": 0.0, "position": 0.0}
        limit = {"rotation": 0.0, "position": 0.0}
        frames = 0
        for f, rot, pos in zip(b["frame"], b["trace_rot"], b["trace_pos"]):
            values = [m[block][f] if f < len(m[block]) else None for block in sample]
            if any(v is None or not math.isfinite(v) for v in values):
                continue
            frames += 1
            for block, v, lim in zip(sample, values, (rot, pos)):
                sample[block] += v
                limit[block] += lim
        if frames == 0:
            return None
        out = {"kind": kind, "frames": frames,
               "pose": (sample["rotation"] + sample["position"]) /
                       (limit["rotation"] + limit["position"])}
        for block in sample:
            out[block] = sample[block] / limit[block]
            out["rms_" + block] = math.sqrt(sample[block] / frames)
            out["rms_%s_bound" % block] = math.sqrt(limit[block] / frames)
        return out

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
        ate = self.values[ATE]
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


class Sweep:
    """report_data.json organised by experiment, setting and estimator."""

    def __init__(self, data):
        self.data = data
        self.info = data["sweep"]
        self.estimators = self.info["estimators"]
        self.metrics = metric_list(data)
        known = data["known_estimators"]
        palette = colormaps["tab10"].colors
        order = known + [e for e in self.estimators if e not in known]
        self.colour = {e: palette[i % len(palette)] for i, e in enumerate(order)}
        self.by_experiment = {e: [] for e in EXPERIMENTS}
        for s in data["settings"]:
            experiment = experiment_of(s)
            s["cells"] = {e: Cell(s, e, s["estimators"][e], self.metrics)
                          for e in self.estimators}
            self.by_experiment[experiment].append(s)
        for settings in self.by_experiment.values():
            settings.sort(key=lambda s: (s["assumed_sigma_px"] if s["experiment"] == "drift"
                                         else 0, s["sigma_px"], s["drift_px"], s["attribution"]))
        self.bound_note = data.get("bound_note", "")
        self._check_bounds(data)
        self.baseline, self.paired_metrics = self._paired(data)
        self.missing = self._missing(known)

    def _paired(self, data):
        """The baseline estimator and the metrics of the paired-difference table, checked; each
        setting's s["paired"][estimator][metric] holds count, mean, lower, upper."""
        baseline = data.get("baseline")
        if baseline not in self.estimators:
            raise ReportDataError(
                "report_data.json: the baseline %s is not one of the estimators (%s)"
                % ("is missing" if baseline is None else "'%s'" % baseline,
                   ", ".join(self.estimators)))
        names = [m["name"] for m in self.metrics]
        paired = data.get("paired_metrics", [])
        for name in paired:
            if name not in names:
                raise ReportDataError("report_data.json: paired metric '%s' is not in "
                                      "\"metrics\"" % name)
        for s in data["settings"]:
            for est in self.estimators:
                if est == baseline:
                    continue
                entry = s.get("paired", {}).get(est, {})
                absent = [m for m in paired if m not in entry]
                if absent and s["trials_done"] > 0:
                    raise ReportDataError(
                        "report_data.json: setting %s has no paired difference of %s for %s"
                        % (s["name"], ", ".join(absent), est))
        return baseline, paired

    def _check_bounds(self, data):
        """A setting with a bound must carry both kinds and, per estimator, the bound kind and the
        per-frame second moments that the efficiency divides by it."""
        for s in data["settings"]:
            bound = s.get("bound")
            if not bound:
                continue
            for kind in ("smoothing", "filtering"):
                if kind not in bound:
                    raise ReportDataError("report_data.json: setting %s has a bound without its "
                                          "%s part" % (s["name"], kind))
            for est in self.estimators:
                raw = s["estimators"][est]
                absent = [k for k in ("bound_kind", "second_moment_trace_rot",
                                      "second_moment_trace_pos") if k not in raw]
                if absent:
                    raise ReportDataError("report_data.json: setting %s has a bound but %s lacks "
                                          "%s" % (s["name"], est, ", ".join(absent)))
                if raw["bound_kind"] not in bound:
                    raise ReportDataError("report_data.json: setting %s: %s has bound kind '%s'"
                                          % (s["name"], est, raw["bound_kind"]))

    def bounded_settings(self):
        """The settings with a bound and trials, in plot order (noise, then noise-inflated)."""
        return [s for e in EXPERIMENTS for s in self.by_experiment[e]
                if s.get("bound") and s["trials_done"] > 0]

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
        if self.bound_note:
            notes.append("Efficiency: %s." % self.bound_note)
        return notes

    def cells(self, experiment, estimator):
        """(setting, cell) of an estimator over an experiment's settings, in plot order."""
        return [(s, s["cells"][estimator]) for s in self.by_experiment[experiment]]

    def attribution_means(self, estimator, metric):
        """(eta, mean of metric) over the attribution settings with eta > 0."""
        pairs = [(s["attribution"], c.mean(metric))
                 for s, c in self.cells("attribution", estimator) if s["attribution"] > 0]
        pairs = [p for p in pairs if math.isfinite(p[1]) and p[1] > 0]
        return [p[0] for p in pairs], [p[1] for p in pairs]
