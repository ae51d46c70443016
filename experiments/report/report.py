"""Figures, tables and checked findings of one viomc sweep.

`viomc report` reads the sweep folder (manifest and per-setting checkpoints), derives the
per-frame series that need the project's C++ code (sample-covariance norms from the exact sums,
average NEES with its chi-square band, the ground-truth path of the sweep's world) and writes
them to report_data.json, with the list of per-trial metrics (data["metrics"]) and each
setting's experiment. This script turns that file into

    figures/*.png (--dpi, 200 by default) and figures/*.svg
    index.html    one page: configuration, tables, figures, findings, benchmark
    report.md     the same tables and findings as Markdown

The work is done by the package viomc_report next to this file: data (report_data.json, the
sweep's settings and cells, statistics), figures, findings and page.

Only the Python standard library, numpy and Debian's matplotlib are used. Run it with
/usr/bin/python3 (a python3 earlier on PATH may lack matplotlib).
"""

import argparse
import json
import sys

from viomc_report.data import ReportDataError, Sweep
from viomc_report.figures import write_figures
from viomc_report.page import write_pages


def main():
    """Command line: --data report_data.json --out REPORT_DIR [--dpi 200]."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", required=True, help="report_data.json from viomc report")
    parser.add_argument("--out", required=True, help="the report folder")
    parser.add_argument("--dpi", type=int, default=200, help="PNG resolution")
    args = parser.parse_args()
    with open(args.data) as f:
        data = json.load(f)
    try:
        sweep = Sweep(data)
    except ReportDataError as e:
        sys.exit("report.py: %s" % e)
    write_pages(sweep, write_figures(sweep, args.out, args.dpi), args.out)


if __name__ == "__main__":
    main()
