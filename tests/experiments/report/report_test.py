"""Unit tests of experiments/report/report.py's pure helpers (run by ctest with /usr/bin/python3).

Usage: report_test.py PATH/TO/report.py
"""

import importlib.util
import sys
import unittest

import numpy as np


def load_report(path):
    spec = importlib.util.spec_from_file_location("report", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class VerticalScaleTest(unittest.TestCase):
    def test_errors_within_two_decades_stay_linear_from_zero(self):
        values = np.array([0.002, 0.01, 0.15])  # max / min = 75 < 100
        scale, lo, hi = report.vertical_scale(values, "ate")
        self.assertEqual(scale, "linear")
        self.assertEqual(lo, 0.0)
        self.assertAlmostEqual(hi, 0.15 + 0.05 * (0.15 - 0.002), places=15)

    def test_errors_over_more_than_two_decades_get_a_log_axis_holding_them_all(self):
        values = np.array([0.0005, 0.01, 0.08])  # max / min = 160 > 100
        scale, lo, hi = report.vertical_scale(values, "ate")
        self.assertEqual(scale, "log")
        self.assertAlmostEqual(lo, 0.0005 / 1.3, places=15)
        self.assertAlmostEqual(hi, 0.08 * 1.3, places=15)
        self.assertTrue(lo < values.min() and values.max() < hi)

    def test_zeros_are_ignored_for_the_span_and_the_lower_limit(self):
        scale, lo, _ = report.vertical_scale(np.array([0.0, 1e-6, 1e-3]), "cov")
        self.assertEqual(scale, "log")
        self.assertAlmostEqual(lo, 1e-6 / 1.3, places=20)
        self.assertEqual(report.vertical_scale(np.array([0.0, 0.0]), "cov")[0], "linear")

    def test_the_scale_factor_is_always_linear_around_its_range(self):
        values = np.array([0.01, 1.0, 1.5])  # rho spans 150x but is a ratio around 1
        scale, lo, hi = report.vertical_scale(values, "scale")
        self.assertEqual(scale, "linear")
        pad = 0.05 * (1.5 - 0.01)
        self.assertAlmostEqual(lo, 0.01 - pad, places=15)
        self.assertAlmostEqual(hi, 1.5 + pad, places=15)


if __name__ == "__main__":
    report = load_report(sys.argv.pop(1))
    unittest.main()
