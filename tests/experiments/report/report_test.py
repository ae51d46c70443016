"""Unit tests of experiments/report/report.py and its package viomc_report (run by ctest with
/usr/bin/python3), on small report_data.json documents built here.

Usage: report_test.py PATH/TO/report.py
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

# The metric list as `viomc report` writes it (data["metrics"]), in trials.csv order.
METRICS = [
    ("ate_se3_rmse", "m", "ATE after SE(3) alignment", False),
    ("ate_posyaw_rmse", "m", "ATE after position and yaw alignment", False),
    ("ate_none_rmse", "m", "ATE without alignment", False),
    ("rpe_trans_rmse", "m", "RPE translation over 1 s", False),
    ("rpe_rot_rmse_deg", "deg", "RPE rotation over 1 s", False),
    ("scale_factor", "", "scale factor rho", False),
    ("nees_pose_mean", "", "mean pose NEES", False),
    ("nees_state_mean", "", "mean state NEES", False),
    ("nees_pose_in_band", "", "fraction of frames with pose NEES in band", False),
    ("final_position_error_m", "m", "position error at the last frame", False),
    ("frames", "", "frames processed", True),
    ("features_in_state_mean", "", "mean features in the state", False),
    ("gating_rejections", "", "measurements rejected by gating", True),
]
ESTIMATORS = ["ekf", "swf"]
FRAMES = 5


def trial(index, offset):
    """One trial object: every metric of METRICS, a value depending on the trial and offset."""
    t = {"trial": index, "diverged": False, "diverged_reason": "", "wall_time_s": 0.5 + index}
    for k, (name, _, _, integer) in enumerate(METRICS):
        t[name] = FRAMES * (k + 1) + index if integer else offset * (1 + 0.1 * k) * (1 + index)
    return t


def setting(index, name, experiment, sigma=0.0, drift=0.0, eta=0.0, assumed=0.5, trials=3):
    """One entry of data["settings"], two estimators, `trials` trials each."""
    cells = {}
    for e, est in enumerate(ESTIMATORS):
        offset = 0.01 * (1 + e) * (1 + sigma + 10 * drift + eta)
        band = [[2.0 + f for f in range(FRAMES)], [9.0 + f for f in range(FRAMES)]]
        cells[est] = {
            "cov_norm": [offset * (f + 1) for f in range(FRAMES)],
            "error_count": [trials] * FRAMES, "nees_count": [trials] * FRAMES,
            "nees_pose": [6.0 + f for f in range(FRAMES)],
            "nees_state": [9.0 + f for f in range(FRAMES)],
            "nees_pose_band": band, "nees_state_band": band,
            "trials": [trial(i, offset) for i in range(trials)]}
    # The paired differences swf - ekf: ATE higher by an interval above zero, NEES straddling 0.
    paired = {"swf": {"ate_se3_rmse": {"count": trials, "mean": 0.002, "lower": 0.001,
                                       "upper": 0.003},
                      "nees_pose_mean": {"count": trials, "mean": -0.5, "lower": -1.5,
                                         "upper": 0.5}}}
    return {"index": index, "name": name, "experiment": experiment, "sigma_px": sigma,
            "drift_px": drift, "attribution": eta, "assumed_sigma_px": assumed,
            "trials_done": trials, "estimators": cells, "paired": paired}


def report_data():
    """A small report_data.json of the new interface. The setting indices are not the paper
    preset's (noise settings at 31..33, drift at 5), so only "experiment" can place them."""
    steps = np.linspace(0.0, 4.0, 20)
    return {
        "sweep": {"folder": "/tmp/sweep", "preset": "test", "version": "0", "git_commit": "",
                  "estimators": ESTIMATORS, "trials": 3, "seed": 1, "world_seed": 2, "shard": 0,
                  "num_shards": 1, "configuration": {"duration": "4"}},
        "known_estimators": ESTIMATORS,
        "frame_period_s": 0.04,
        "metrics": [{"name": n, "unit": u, "brief": b, "integer": i} for n, u, b, i in METRICS],
        "baseline": "ekf",
        "paired_metrics": ["ate_se3_rmse", "nees_pose_mean"],
        "settings": [setting(31, "noise-0.25", "noise", sigma=0.25, assumed=0.25),
                     setting(32, "noise-0.5", "noise", sigma=0.5),
                     setting(33, "noise-1", "noise", sigma=1.0, assumed=1.0),
                     setting(5, "drift-0.01", "drift", drift=0.01),
                     setting(6, "drift-0.1", "drift", drift=0.1)],
        "trajectory": {"world_seed": 2, "duration_s": 4.0, "path_length_m": 10.0,
                       "t": list(steps), "T_sb": [[x, np.sin(x), 0.1 * x] for x in steps],
                       "alpha_b": [[0.0, 0.1, 9.8]] * 20, "omega_b": [[0.0, 0.0, 0.1]] * 20},
    }


def without_metric(data, name):
    """data with the metric `name` gone from data["metrics"] and from every trial."""
    data["metrics"] = [m for m in data["metrics"] if m["name"] != name]
    for s in data["settings"]:
        for cell in s["estimators"].values():
            for t in cell["trials"]:
                del t[name]
    return data


class VerticalScaleTest(unittest.TestCase):
    def test_errors_within_two_decades_stay_linear_from_zero(self):
        values = np.array([0.002, 0.01, 0.15])  # max / min = 75 < 100
        scale, lo, hi = figures.vertical_scale(values, data.ATE)
        self.assertEqual(scale, "linear")
        self.assertEqual(lo, 0.0)
        self.assertAlmostEqual(hi, 0.15 + 0.05 * (0.15 - 0.002), places=15)

    def test_errors_over_more_than_two_decades_get_a_log_axis_holding_them_all(self):
        values = np.array([0.0005, 0.01, 0.08])  # max / min = 160 > 100
        scale, lo, hi = figures.vertical_scale(values, data.ATE)
        self.assertEqual(scale, "log")
        self.assertAlmostEqual(lo, 0.0005 / 1.3, places=15)
        self.assertAlmostEqual(hi, 0.08 * 1.3, places=15)
        self.assertTrue(lo < values.min() and values.max() < hi)

    def test_zeros_are_ignored_for_the_span_and_the_lower_limit(self):
        scale, lo, _ = figures.vertical_scale(np.array([0.0, 1e-6, 1e-3]), data.COV_NORM)
        self.assertEqual(scale, "log")
        self.assertAlmostEqual(lo, 1e-6 / 1.3, places=20)
        self.assertEqual(figures.vertical_scale(np.array([0.0, 0.0]), data.COV_NORM)[0],
                         "linear")

    def test_the_scale_factor_is_always_linear_around_its_range(self):
        values = np.array([0.01, 1.0, 1.5])  # rho spans 150x but is a ratio around 1
        scale, lo, hi = figures.vertical_scale(values, data.SCALE)
        self.assertEqual(scale, "linear")
        pad = 0.05 * (1.5 - 0.01)
        self.assertAlmostEqual(lo, 0.01 - pad, places=15)
        self.assertAlmostEqual(hi, 1.5 + pad, places=15)


class MetricListTest(unittest.TestCase):
    def test_the_named_metrics_are_trials_csv_columns_of_the_list(self):
        listed = [m[0] for m in METRICS]
        for name in list(data.REQUIRED_METRICS) + [p.values for p in figures.PLOTTED
                                                   if p.values != data.COV_NORM]:
            self.assertIn(name, listed)

    def test_cell_values_are_the_listed_metrics_over_the_trials_that_did_not_diverge(self):
        d = report_data()
        d["settings"][0]["estimators"]["ekf"]["trials"][2]["diverged"] = True
        sweep = data.Sweep(d)
        cell = d["settings"][0]["cells"]["ekf"]
        self.assertEqual(list(cell.values), [m[0] for m in METRICS] + [data.COV_NORM])
        trials = d["settings"][0]["estimators"]["ekf"]["trials"][:2]
        for name, *_ in METRICS:
            self.assertEqual(list(cell.values[name]), [t[name] for t in trials])
        self.assertEqual(sweep.metrics, d["metrics"])

    def test_a_metric_added_to_the_list_appears_in_the_generic_table(self):
        d = report_data()
        d["metrics"].insert(3, {"name": "loop_closures", "unit": "", "brief": "loops closed",
                                "integer": True})
        d["metrics"].append({"name": "yaw_drift", "unit": "deg/s", "brief": "yaw drift rate",
                             "integer": False})
        for s in d["settings"]:
            for cell in s["estimators"].values():
                for t in cell["trials"]:
                    t["loop_closures"] = t["trial"] + 1  # 1, 2, 3: mean 2
                    t["yaw_drift"] = 0.25
        sweep = data.Sweep(d)
        header, rows, note = page.metric_table(sweep, "noise")
        self.assertEqual(header[3:], ["ate_se3_rmse [m]", "ate_posyaw_rmse [m]",
                                      "ate_none_rmse [m]", "loop_closures",
                                      "rpe_trans_rmse [m]", "rpe_rot_rmse_deg [deg]",
                                      "scale_factor", "nees_pose_mean", "nees_state_mean",
                                      "nees_pose_in_band", "final_position_error_m [m]",
                                      "frames", "features_in_state_mean", "gating_rejections",
                                      "yaw_drift [deg/s]"])
        self.assertEqual(len(rows), 3 * len(ESTIMATORS))
        self.assertEqual([r[:3] for r in rows[:2]], [["noise-0.25", "0.25", "ekf"],
                                                     ["noise-0.25", "0.25", "swf"]])
        self.assertEqual(rows[0][header.index("loop_closures")], "2.0")
        self.assertEqual(rows[0][header.index("yaw_drift [deg/s]")], "0.25")
        self.assertEqual(rows[0][header.index("frames")], "%.1f" % (FRAMES * 11 + 1))
        self.assertIn("loop_closures: loops closed", note)
        self.assertIn("yaw_drift: yaw drift rate", note)

    def test_a_missing_required_metric_is_a_clear_error(self):
        for name in data.REQUIRED_METRICS:
            with self.assertRaises(data.ReportDataError) as caught:
                data.Sweep(without_metric(report_data(), name))
            message = str(caught.exception)
            self.assertIn("'%s' is missing" % name, message)
            self.assertIn(data.REQUIRED_METRICS[name], message)

    def test_no_metric_list_and_a_trial_lacking_a_listed_metric_are_clear_errors(self):
        d = report_data()
        del d["metrics"]
        with self.assertRaisesRegex(data.ReportDataError, "no \"metrics\" list"):
            data.Sweep(d)
        d = report_data()
        del d["settings"][1]["estimators"]["swf"]["trials"][1]["gating_rejections"]
        with self.assertRaisesRegex(data.ReportDataError, "setting noise-0.5, estimator swf: "
                                    "trial 1 has no 'gating_rejections'"):
            data.Sweep(d)
        d = report_data()
        d["metrics"].append(dict(d["metrics"][0]))
        with self.assertRaisesRegex(data.ReportDataError, "'ate_se3_rmse' used twice"):
            data.Sweep(d)

    def test_a_metric_not_named_by_the_report_may_go(self):
        sweep = data.Sweep(without_metric(report_data(), "gating_rejections"))
        header, _, _ = page.metric_table(sweep, "drift")
        self.assertNotIn("gating_rejections", header)
        self.assertEqual(len(header), 3 + len(METRICS) - 1)


class ExperimentTest(unittest.TestCase):
    def test_the_experiment_is_the_settings_field_not_its_index(self):
        d = report_data()
        d["settings"].append(setting(12, "odd-one", "attribution", eta=0.05))
        sweep = data.Sweep(d)
        self.assertEqual([s["name"] for s in sweep.by_experiment["noise"]],
                         ["noise-0.25", "noise-0.5", "noise-1"])
        self.assertEqual([s["name"] for s in sweep.by_experiment["drift"]],
                         ["drift-0.01", "drift-0.1"])
        self.assertEqual([s["name"] for s in sweep.by_experiment["attribution"]], ["odd-one"])
        self.assertEqual(sweep.by_experiment["noise-inflated"], [])
        self.assertIn("Experiment noise-inflated: not tested in this sweep.", sweep.missing)

    def test_a_missing_or_unknown_experiment_is_a_clear_error(self):
        d = report_data()
        del d["settings"][3]["experiment"]
        with self.assertRaisesRegex(data.ReportDataError,
                                    "setting drift-0.01 has experiment none; expected one of "
                                    "noise, noise-inflated, drift, attribution"):
            data.Sweep(d)
        d = report_data()
        d["settings"][0]["experiment"] = "Noise"
        with self.assertRaisesRegex(data.ReportDataError, "experiment 'Noise'"):
            data.Sweep(d)


class PairedTest(unittest.TestCase):
    """The paired-difference table and the variants' configuration rows."""

    def test_each_setting_and_other_estimator_gets_a_row_with_its_interval_and_verdict(self):
        header, rows, note = page.paired_table(data.Sweep(report_data()))
        self.assertEqual(header[:3], ["setting", "estimator", "pairs"])
        self.assertIn("ate_se3_rmse difference [m]", header)
        self.assertEqual(len(rows), 5)  # five settings, one estimator besides the baseline
        self.assertEqual(rows[0][:3], ["noise-0.25", "swf", "3"])
        self.assertEqual(rows[0][3:], ["0.002 [0.001, 0.003]", "higher",
                                       "-0.5 [-1.5, 0.5]", "no difference shown"])
        self.assertIn("against ekf", note)

    def test_an_interval_below_zero_reads_lower_and_a_missing_one_no_difference(self):
        d = report_data()
        d["settings"][0]["paired"]["swf"]["ate_se3_rmse"] = {
            "count": 3, "mean": -0.002, "lower": -0.003, "upper": -0.001}
        d["settings"][1]["paired"]["swf"]["ate_se3_rmse"] = {
            "count": 1, "mean": 0.002, "lower": None, "upper": None}
        rows = page.paired_table(data.Sweep(d))[1]
        self.assertEqual(rows[0][4], "lower")
        self.assertEqual(rows[1][3:5], ["0.002 [n/a, n/a]", "no difference shown"])

    def test_a_baseline_that_did_not_run_or_a_missing_difference_is_a_clear_error(self):
        d = report_data()
        d["baseline"] = "batch"
        with self.assertRaisesRegex(data.ReportDataError, "baseline 'batch' is not one of"):
            data.Sweep(d)
        d = report_data()
        del d["settings"][2]["paired"]["swf"]["nees_pose_mean"]
        with self.assertRaisesRegex(data.ReportDataError,
                                    "setting noise-1 has no paired difference of nees_pose_mean"):
            data.Sweep(d)

    def test_a_variant_row_names_its_base_and_the_options_that_differ(self):
        info = {"estimators": ["ekf", "ekf-k", "ekf-same"],
                "configuration": {"ekf.max-features": "60", "ekf.gate": "0.99",
                                  "ekf-k.base": "ekf", "ekf-k.max-features": "30",
                                  "ekf-k.gate": "0.99", "ekf-same.base": "ekf",
                                  "ekf-same.max-features": "60", "ekf-same.gate": "0.99"}}
        self.assertEqual(page.variant_rows(info),
                         [["variant ekf-k", "ekf with max-features=30"],
                          ["variant ekf-same", "ekf with the same options"]])

    def test_the_configuration_names_the_world_seed_or_else_the_scenario_folder(self):
        d = report_data()
        rows = dict(map(tuple, page.configuration_rows(data.Sweep(d))))
        self.assertEqual(rows["world seed"], "2")
        self.assertNotIn("scenario", rows)
        d = report_data()
        d["sweep"]["world_seed"] = None
        d["trajectory"].update({"world_seed": None, "scenario": "/data/run1"})
        rows = dict(map(tuple, page.configuration_rows(data.Sweep(d))))
        self.assertEqual(rows["scenario"], "/data/run1")
        self.assertNotIn("world seed", rows)


def with_bounds(d, factors, bounded=("noise-0.5", "noise-1")):
    """d with a Cramer-Rao bound on the settings named in `bounded`, built so that each
    estimator's efficiency is known: on the filtering grid (frames 0, 2, 4) the sample second
    moments are factors[est] times the bound (rotation, position and so pose alike); on the other
    frames, which the filtering bound does not hold, they are 1000 times, and frame 2 of swf has
    no trial (None), so it drops out of swf's sums."""
    grid = [0, 2, 4]
    for s in d["settings"]:
        if s["name"] not in bounded:
            continue
        scale = s["sigma_px"] ** 2
        rot = [scale * 1e-6 * (1 + f) for f in range(FRAMES)]
        pos = [scale * 1e-4 * (2 + f * f) for f in range(FRAMES)]
        s["bound"] = {
            "smoothing": {"frame": list(range(FRAMES)), "trace_rot": [0.5 * v for v in rot],
                          "trace_pos": [0.5 * v for v in pos]},
            "filtering": {"frame": grid, "trace_rot": [rot[f] for f in grid],
                          "trace_pos": [pos[f] for f in grid]}}
        for est, cell in s["estimators"].items():
            k = factors[est]
            cell["bound_kind"] = "filtering"
            cell["second_moment_trace_rot"] = [(k if f in grid else 1000) * rot[f]
                                               for f in range(FRAMES)]
            cell["second_moment_trace_pos"] = [(k if f in grid else 1000) * pos[f]
                                               for f in range(FRAMES)]
        s["estimators"]["swf"]["second_moment_trace_pos"][2] = None
    return d


class EfficiencyTest(unittest.TestCase):
    """The efficiency against the Cramer-Rao bound on a case whose value is known."""

    def test_the_efficiency_is_the_factor_built_in_over_the_bounds_frames(self):
        sweep = data.Sweep(with_bounds(report_data(), {"ekf": 2.0, "swf": 1.25}))
        for s in sweep.bounded_settings():
            ekf, swf = s["cells"]["ekf"].efficiency(), s["cells"]["swf"].efficiency()
            self.assertEqual((ekf["kind"], ekf["frames"], swf["frames"]), ("filtering", 3, 2))
            for block in ("rotation", "position", "pose"):
                self.assertAlmostEqual(ekf[block], 2.0, places=12)
                self.assertAlmostEqual(swf[block], 1.25, places=12)
            bound = s["bound"]["filtering"]["trace_pos"]
            self.assertAlmostEqual(ekf["rms_position_bound"], math.sqrt(sum(bound) / 3), 15)
            self.assertAlmostEqual(ekf["rms_position"], math.sqrt(2 * sum(bound) / 3), 15)
        self.assertEqual([s["name"] for s in sweep.bounded_settings()], ["noise-0.5", "noise-1"])
        for s in sweep.data["settings"]:
            if s["name"] not in ("noise-0.5", "noise-1"):
                self.assertIsNone(s["cells"]["ekf"].efficiency())

    def test_the_smoothing_bound_takes_every_frame(self):
        d = with_bounds(report_data(), {"ekf": 2.0, "swf": 1.25})
        cell = d["settings"][1]["estimators"]["ekf"]
        cell["bound_kind"] = "smoothing"
        bound = d["settings"][1]["bound"]["smoothing"]
        cell["second_moment_trace_rot"] = [3.0 * v for v in bound["trace_rot"]]
        cell["second_moment_trace_pos"] = [3.0 * v for v in bound["trace_pos"]]
        eff = data.Sweep(d).data["settings"][1]["cells"]["ekf"].efficiency()
        self.assertEqual((eff["kind"], eff["frames"]), ("smoothing", FRAMES))
        self.assertAlmostEqual(eff["pose"], 3.0, places=12)

    def test_the_finding_names_the_estimator_nearest_the_bound_with_its_numbers(self):
        sweep = data.Sweep(with_bounds(report_data(), {"ekf": 2.0, "swf": 1.25}))
        text = findings.find_efficiency(sweep)
        self.assertTrue(text.startswith("Nearest the Cramer-Rao bound: swf, the pose efficiency "
                                        "nearest 1 at 2 of 2 settings"), text)
        self.assertIn("noise-0.5 1.25, noise-1 1.25", text)
        self.assertIn("ekf: noise-0.5 2, noise-1 2", text)
        # Below the bound counts by its distance from 1: 0.9 is nearer than 1.25.
        sweep = data.Sweep(with_bounds(report_data(), {"ekf": 0.9, "swf": 1.25}))
        self.assertTrue(findings.find_efficiency(sweep).startswith(
            "Nearest the Cramer-Rao bound: ekf"))

    def test_without_a_bound_the_report_says_why_and_what_the_bound_leaves_out(self):
        d = report_data()
        d["bound_note"] = "this sweep ran without --bound"
        sweep = data.Sweep(d)
        self.assertIsNone(findings.find_efficiency(sweep))
        self.assertIn("Efficiency: this sweep ran without --bound.", sweep.missing)
        header, rows, _ = page.efficiency_table(sweep)
        self.assertEqual(rows, [])

    def test_a_bound_without_the_second_moments_is_a_clear_error(self):
        d = with_bounds(report_data(), {"ekf": 2.0, "swf": 1.25})
        del d["settings"][1]["estimators"]["swf"]["second_moment_trace_rot"]
        with self.assertRaisesRegex(data.ReportDataError, "setting noise-0.5 has a bound but swf "
                                    "lacks second_moment_trace_rot"):
            data.Sweep(d)


class ScriptTest(unittest.TestCase):
    """report.py end to end on a small report_data.json."""

    def run_script(self, d, out):
        path = os.path.join(out, "report_data.json")
        with open(path, "w") as f:
            json.dump(d, f)
        return subprocess.run([sys.executable, script, "--data", path, "--out", out, "--dpi",
                               "40"], capture_output=True, text=True)

    def test_writes_the_figures_and_the_pages_with_every_metric(self):
        with tempfile.TemporaryDirectory() as out:
            run = self.run_script(report_data(), out)
            self.assertEqual(run.returncode, 0, run.stderr)
            names = sorted(os.listdir(os.path.join(out, "figures")))
            expected = ["trajectory"] + ["%s-%s" % (e, p.figure) for e in ("noise", "drift")
                                         for p in figures.PLOTTED]
            expected += ["noise-nees", "drift-nees"]
            self.assertEqual(names, sorted(n + x for n in expected for x in (".png", ".svg")))
            with open(os.path.join(out, "report.md")) as f:
                md = f.read()
            with open(os.path.join(out, "index.html")) as f:
                index = f.read()
            for name, unit, brief, _ in METRICS:
                column = "%s [%s]" % (name, unit) if unit else name
                self.assertIn("| %s |" % column, md)
                self.assertIn("<th>%s</th>" % column, index)
                self.assertIn("%s: %s" % (name, brief), md)
            for name in expected:
                self.assertIn('src="figures/%s.png"' % name, index)
            self.assertIn("## Paired differences against ekf", md)
            self.assertIn("<h2 id='paired'>Paired differences against ekf</h2>", index)

    def test_a_bound_gives_the_efficiency_table_figure_and_finding(self):
        d = with_bounds(report_data(), {"ekf": 2.0, "swf": 1.25})
        with tempfile.TemporaryDirectory() as out:
            run = self.run_script(d, out)
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertTrue(os.path.exists(os.path.join(out, "figures", "efficiency.png")))
            with open(os.path.join(out, "report.md")) as f:
                md = f.read()
            self.assertIn("**Finding.** Nearest the Cramer-Rao bound: swf", md)
            self.assertIn("| noise-1 | 1 | 1 | ekf | filtering | 3 |", md)
            self.assertIn("Drift (no white noise): no Cramer-Rao bound", md)
            with open(os.path.join(out, "index.html")) as f:
                self.assertIn('src="figures/efficiency.png"', f.read())

    def test_a_missing_required_metric_stops_the_script_with_the_message(self):
        with tempfile.TemporaryDirectory() as out:
            run = self.run_script(without_metric(report_data(), "scale_factor"), out)
            self.assertEqual(run.returncode, 1)
            self.assertIn("report.py: report_data.json: the metric 'scale_factor' is missing",
                          run.stderr)
            self.assertNotIn("Traceback", run.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "index.html")))


if __name__ == "__main__":
    script = os.path.abspath(sys.argv.pop(1))
    sys.path.insert(0, os.path.dirname(script))
    from viomc_report import data, figures, findings, page  # noqa: E402
    unittest.main()
