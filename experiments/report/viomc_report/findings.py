"""The paper's claims checked on one sweep: per claim and estimator, held or not, and why."""

import math

from .data import ATE, SCALE, fit_exponential, wilson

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
    means = [s["cells"][est].mean(ATE) for s in settings]
    medians = [s["cells"][est].median(ATE) for s in settings]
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
    return a.mean(ATE), b.mean(ATE), a.mean(SCALE), b.mean(SCALE)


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
        bias_lo, bias_hi = abs(lo.mean(SCALE) - 1), abs(hi.mean(SCALE) - 1)
        ok = hi.mean(ATE) > lo.mean(ATE) and bias_hi > bias_lo
        verdicts.append(ok)
        parts.append("assumed %g: sigma_b %g -> %g, mean ATE %s -> %s m, |mean rho - 1| %s -> %s"
                     % (assumed, group[0]["drift_px"], group[-1]["drift_px"],
                        fmt(lo.mean(ATE)), fmt(hi.mean(ATE)), fmt(bias_lo), fmt(bias_hi)))
    if not verdicts:
        return None, NOT_TESTED + " (needs two drift levels at one assumed sigma)" + (
            ": " + "; ".join(parts) if parts else "")
    return all(verdicts), "; ".join(parts)


def growth(sweep, est, experiment, key):
    """Mean ATE at the largest corruption over that at the smallest, in one experiment."""
    settings = sorted(settings_where(sweep, experiment, lambda s: True), key=lambda s: s[key])
    if len(settings) < 2 or settings[0][key] == settings[-1][key]:
        return None
    first, last = settings[0]["cells"][est].mean(ATE), settings[-1]["cells"][est].mean(ATE)
    return last / first if first > 0 else float("nan")


def find_attribution(sweep, est):
    """Attribution degrades fastest: exponential fit and growth ratio against the others."""
    eta, mean = sweep.attribution_means(est, ATE)
    fit = fit_exponential(eta, mean)
    ratio = growth(sweep, est, "attribution", "attribution")
    if fit is None or ratio is None:
        return None, NOT_TESTED + " (needs two attribution settings with eta > 0)"
    a, b, r2 = fit
    others = {e: growth(sweep, est, e, k) for e, k in (("noise", "sigma_px"),
                                                      ("drift", "drift_px"))}
    others = {e: g for e, g in others.items() if g is not None and math.isfinite(g)}
    worst = {e: max((c.mean(ATE) for s in settings_where(sweep, e, lambda s: True)
                     for c in [s["cells"][est]] if math.isfinite(c.mean(ATE))), default=None)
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


def nearest_bound(sweep, estimators):
    """(estimator, wins, settings) of the estimators nearest their Cramer-Rao bound: at each
    setting with a bound, the one whose pose efficiency is nearest 1 (smallest |log|) wins; the
    most wins, ties broken by the smaller median |log efficiency|. None without any."""
    wins = {e: 0 for e in estimators}
    logs = {e: [] for e in estimators}
    settings = 0
    for s in sweep.bounded_settings():
        values = {}
        for est in estimators:
            eff = s["cells"][est].efficiency()
            if eff is not None and eff["pose"] > 0 and math.isfinite(eff["pose"]):
                values[est] = abs(math.log(eff["pose"]))
                logs[est].append(values[est])
        if values:
            settings += 1
            wins[min(values, key=values.get)] += 1
    if settings == 0:
        return None
    best = min(estimators, key=lambda e: (-wins[e], sorted(logs[e])[len(logs[e]) // 2]
                                          if logs[e] else math.inf))
    return best, wins[best], settings


def find_efficiency(sweep):
    """The finding on efficiency: which estimator is nearest its bound, with every estimator's
    pose efficiency per setting (and position / rotation of the nearest); None without a bound.
    With the batch in the sweep, the nearest of the causal estimators too."""
    nearest = nearest_bound(sweep, sweep.estimators)
    if nearest is None:
        return None
    best, wins, settings = nearest

    def numbers(est, key):
        return ", ".join("%s %s" % (s["name"], fmt(s["cells"][est].efficiency()[key], 3))
                         for s in sweep.bounded_settings()
                         if s["cells"][est].efficiency() is not None)

    text = ("Nearest the Cramer-Rao bound: %s, the pose efficiency nearest 1 at %d of %d settings "
            "with a bound (%s; position %s; rotation %s)."
            % (best, wins, settings, numbers(best, "pose"), numbers(best, "position"),
               numbers(best, "rotation")))
    others = [e for e in sweep.estimators if e != best]
    if others:
        text += " Pose efficiency of the others: %s." % "; ".join(
            "%s: %s" % (e, numbers(e, "pose")) for e in others)
    causal = [e for e in sweep.estimators
              if any(s["cells"][e].efficiency() is not None and
                     s["cells"][e].efficiency()["kind"] == "filtering"
                     for s in sweep.bounded_settings())]
    if best not in causal and causal:
        c_best, c_wins, c_settings = nearest_bound(sweep, causal)
        text += (" Of the causal estimators (against the filtering bound) %s is nearest, at %d "
                 "of %d settings." % (c_best, c_wins, c_settings))
    return text
