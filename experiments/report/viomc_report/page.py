"""The report's pages: index.html (configuration, findings, tables, figures, benchmark) and
report.md (the same tables and findings as Markdown)."""

import html
import math
import os

import numpy as np

from .data import ATE, ATTAINABLE, COV_NORM, EXPERIMENTS, FRAMES, NOT_BOUNDED, RPE, SCALE
from .data import TITLES, wilson
from .figures import PLOTTED
from .findings import NOT_TESTED, find_efficiency, findings, fmt, verdict


def experiment_table(sweep, experiment):
    """Header and rows of an experiment's table. "cov norm": ||Sigma(t)||_F over the frames;
    "NEES in band": fraction of frames whose average pose NEES is inside its 95% band."""
    header = ["setting", "assumed px", "estimator", "trials", "diverged", "ATE median [m]",
              "ATE mean [m]", "RPE median [m]", "RPE mean [m]", "cov norm median",
              "cov norm mean", "rho median", "rho mean", "NEES in band", "P(ATE > 2 mean)"]
    attainable = ATTAINABLE in sweep.estimators
    if attainable:
        header.insert(7, "attainable ATE mean (%s) [m]" % ATTAINABLE)
    rows = []
    for s in sweep.by_experiment[experiment]:
        for est in sweep.estimators:
            c = s["cells"][est]
            k, n = c.tail()
            lo, hi = wilson(k, n)
            best = [fmt(s["cells"][ATTAINABLE].mean(ATE))] if attainable else []
            rows.append([s["name"], "%g" % s["assumed_sigma_px"], est,
                         "%d/%d" % (len(c.trials), sweep.info["trials"]), str(c.diverged),
                         fmt(c.median(ATE)), fmt(c.mean(ATE))] + best + [fmt(c.median(RPE)),
                         fmt(c.mean(RPE)), fmt(c.median(COV_NORM)), fmt(c.mean(COV_NORM)),
                         fmt(c.median(SCALE)), fmt(c.mean(SCALE)), fmt(c.nees_in_band(), 2),
                         "%d/%d [%s, %s]" % (k, n, fmt(lo, 2), fmt(hi, 2)) if n else "n/a"])
    return header, rows


def metric_table(sweep, experiment):
    """Header, rows and note of the table of every per-trial metric that report_data.json lists
    (data["metrics"], in trials.csv order): its mean per setting and estimator."""
    header = ["setting", "assumed px", "estimator"] + [
        "%s [%s]" % (m["name"], m["unit"]) if m["unit"] else m["name"] for m in sweep.metrics]
    rows = []
    for s in sweep.by_experiment[experiment]:
        for est in sweep.estimators:
            c = s["cells"][est]
            means = [c.mean(m["name"]) for m in sweep.metrics]
            rows.append([s["name"], "%g" % s["assumed_sigma_px"], est] + [
                "%.1f" % v if m["integer"] and math.isfinite(v) else fmt(v)
                for m, v in zip(sweep.metrics, means)])
    note = ("Every metric of trials.csv, its mean over the trials that did not diverge: %s."
            % "; ".join("%s: %s" % (m["name"], m["brief"]) for m in sweep.metrics))
    return header, rows, note


def paired_table(sweep):
    """Header, rows and note of the paired differences against the baseline: per setting and
    other estimator, the mean per-trial difference (estimator - baseline) of each paired metric
    with its 95% Student-t interval, over the trials both finished."""
    units = {m["name"]: m["unit"] for m in sweep.metrics}
    header = ["setting", "estimator", "pairs"]
    for name in sweep.paired_metrics:
        header.append("%s difference%s" % (name, " [%s]" % units[name] if units[name] else ""))
        header.append("%s: estimator vs %s" % (name, sweep.baseline))
    rows = []
    others = [e for e in sweep.estimators if e != sweep.baseline]
    for experiment in EXPERIMENTS:
        for s in sweep.by_experiment[experiment]:
            for est in others:
                entry = s.get("paired", {}).get(est, {})
                if not entry:
                    continue
                row = [s["name"], est, str(min(entry[m]["count"] for m in sweep.paired_metrics))]
                for name in sweep.paired_metrics:
                    d = entry[name]
                    row.append("%s [%s, %s]" % (fmt(d["mean"], 3), fmt(d["lower"], 3),
                                                fmt(d["upper"], 3)))
                    if d["lower"] is not None and d["lower"] > 0:
                        row.append("higher")
                    elif d["upper"] is not None and d["upper"] < 0:
                        row.append("lower")
                    else:
                        row.append("no difference shown")
                rows.append(row)
    note = ("Paired differences against %s: for each trial both ran without diverging (the same "
            "simulated inputs), the estimator's value minus %s's; mean and 95%% Student-t "
            "interval over those trials. Pairing removes the spread the trials share, so it "
            "shows differences that overlapping boxes hide. \"higher\"/\"lower\": the whole "
            "interval is above/below zero. For ATE lower is better; for the average pose NEES "
            "nearer 6 is." % (sweep.baseline, sweep.baseline))
    return header, rows, note


def efficiency_table(sweep):
    """Header, rows and note of the efficiency against the Cramer-Rao bound, per setting with a
    bound and estimator (data.Cell.efficiency)."""
    header = ["setting", "sigma_p px", "assumed px", "estimator", "bound", "frames",
              "position RMS error [m]", "position RMS bound [m]", "position efficiency",
              "rotation RMS error [rad]", "rotation RMS bound [rad]", "rotation efficiency",
              "pose efficiency", "ATE mean [m]"]
    attainable = ATTAINABLE in sweep.estimators
    if attainable:
        header.append("attainable ATE mean (%s) [m]" % ATTAINABLE)
    rows = []
    for s in sweep.bounded_settings():
        for est in sweep.estimators:
            c = s["cells"][est]
            eff = c.efficiency()
            if eff is None:
                continue
            rows.append([s["name"], "%g" % s["sigma_px"], "%g" % s["assumed_sigma_px"], est,
                         eff["kind"], str(eff["frames"]), fmt(eff["rms_position"], 3),
                         fmt(eff["rms_position_bound"], 3), fmt(eff["position"], 3),
                         fmt(eff["rms_rotation"], 3), fmt(eff["rms_rotation_bound"], 3),
                         fmt(eff["rotation"], 3), fmt(eff["pose"], 3), fmt(c.mean(ATE))] +
                        ([fmt(s["cells"][ATTAINABLE].mean(ATE))] if attainable else []))
    note = ("Efficiency = trace of the mean sample second moment of the pose error over the trace "
            "of the mean Cramer-Rao bound, over the bound's frames: the filtering bound (data up "
            "to the frame, on its time grid) for causal estimators, the smoothing bound (all the "
            "data, every frame) for %s; 1 attains the bound. Error without alignment (rotation "
            "Log(R^T R_est), position T_est - T), M(k) = S(k) / N(k) over the trials that reached "
            "frame k; pose = rotation and position traces together (rad^2 + m^2). The bound is "
            "that of the true sigma_p, so an inflated assumed sigma shows as lost efficiency. "
            "RMS = sqrt of the mean trace over those frames." % ATTAINABLE)
    return header, rows, note


def benchmark_table(sweep):
    """Per estimator: wall time per frame and per trial, real-time factor, divergences."""
    header = ["estimator", "trials", "ms/frame median", "ms/frame p90", "s/trial median",
              "s/trial p90", "real-time factor (median)", "diverged"]
    period = sweep.data["frame_period_s"]
    rows = []
    for est in sweep.estimators:
        trials = [t for s in sweep.data["settings"] for t in s["cells"][est].trials]
        wall = np.array([t["wall_time_s"] for t in trials], float)
        frames = np.array([t[FRAMES] for t in trials], float)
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


def variant_rows(info):
    """("variant NAME", "BASE with OPTION=VALUE ...") for each estimator that is a variant: the
    manifest records its base (NAME.base) and every resolved option (NAME.OPTION); the options
    shown are those that differ from the base's own (BASE.OPTION)."""
    config = info["configuration"]
    rows = []
    for est in info["estimators"]:
        base = config.get(est + ".base")
        if base is None:
            continue
        differ = ["%s=%s" % (key[len(est) + 1:], value) for key, value in sorted(config.items())
                  if key.startswith(est + ".") and key != est + ".base"
                  and config.get(base + key[len(est):]) != value]
        rows.append(["variant " + est, "%s with %s" % (base, ", ".join(differ) or
                                                        "the same options")])
    return rows


def configuration_rows(sweep):
    """(option, value) rows describing the run."""
    info = sweep.info
    traj = sweep.data["trajectory"]
    rows = [["preset", info["preset"]], ["estimators", ", ".join(info["estimators"])],
            ["trials per setting", str(info["trials"])], ["seed", str(info["seed"])],
            ["scenario", traj["scenario"]] if traj.get("scenario") else
            ["world seed", str(info["world_seed"])]]
    rows += variant_rows(info)
    rows += [["duration [s]", info["configuration"].get("duration", "?")],
             ["program", "viomc %s (%s)" % (info["version"], info["git_commit"] or "commit unknown")],
             ["sweep folder", info["folder"]]]
    if info["num_shards"] > 1:
        rows.append(["shard", "%d of %d" % (info["shard"], info["num_shards"])])
    rows.append(["path length [m]", fmt(traj["path_length_m"])])
    return rows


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
.untested{color:#666;font-style:italic}.missing{background:#fff4d6;padding:0.5em 1em}
.wide{overflow-x:auto}"""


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

    header, rows, note = paired_table(sweep)
    if rows:
        title = "Paired differences against %s" % sweep.baseline
        h.append("<h2 id='paired'>%s</h2><p>%s</p>" % (html.escape(title), html.escape(note)))
        h.append("<div class='wide'>%s</div>" % html_table(header, rows))
        md += ["## %s\n" % title, note + "\n", md_table(header, rows)]

    h.append("<h2 id='efficiency'>Efficiency against the Cramer-Rao bound</h2>")
    md.append("## Efficiency against the Cramer-Rao bound\n")
    header, rows, note = efficiency_table(sweep)
    if rows:
        finding = find_efficiency(sweep)
        h.append("<p><b>Finding.</b> %s</p><p>%s</p>" % (html.escape(finding), html.escape(note)))
        h.append("<div class='wide'>%s</div>" % html_table(header, rows))
        md += ["**Finding.** %s\n" % finding, note + "\n", md_table(header, rows)]
        if "efficiency" in figures:
            h.append(figure_html("efficiency", "Efficiency against the Cramer-Rao bound over "
                                 "sigma_p, per estimator (noise: solid; noise-inflated: dashed); "
                                 "1 attains the bound."))
    else:
        why = sweep.bound_note or "no setting of this sweep has a bound (white-noise settings only)"
        h.append("<p class='untested'>%s.</p>" % html.escape(why))
        md.append("%s.\n" % why)
    for experiment, line in NOT_BOUNDED.items():
        if sweep.by_experiment[experiment]:
            h.append("<p>%s: %s.</p>" % (html.escape(TITLES[experiment]), html.escape(line)))
            md.append("%s: %s.\n" % (TITLES[experiment], line))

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
        header, rows, note = metric_table(sweep, experiment)
        h.append("<p>%s</p>" % html.escape(note))
        h.append("<div class='wide'>%s</div>" % html_table(header, rows))
        md += [note + "\n", md_table(header, rows)]
        for plotted in PLOTTED:
            name = "%s-%s" % (experiment, plotted.figure)
            if name in figures:
                h.append(figure_html(name, "%s: %s. Boxes Q1-Q3, median line, mean triangle, "
                                     "whiskers 1.5 IQR, fliers; one box per estimator."
                                     % (TITLES[experiment], plotted.title)))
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
