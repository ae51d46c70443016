#!/usr/bin/env bash
# The README's main job: set up and build, then run the quick Monte-Carlo sweep (8 settings of
# the paper's four experiments, 6 trials of 15 s) for the default estimators (ekf, swf) on all cores,
# with --bound: the Cramer-Rao bound of its three white-noise settings (~1 s CPU each), so the
# report has the efficiency. The reference `batch` stays out: it would multiply the sweep's cost
# (add --estimators ekf,swf,batch to include it; README).
# Output: out/quick (replaced on each run): manifest.json, trials.csv, summary.csv, stats/, bound/;
# then its report, out/quick-report: index.html, report.md, figures/ (viomc report).
# Extra arguments go to `viomc sweep` (e.g. --trials 10).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
viomc=${VIOMC_BUILD_DIR:-$root/build}/experiments/viomc
estimators=$("$viomc" sweep --help | sed -n 's/.*--estimators arg (=\([^)]*\)).*/\1/p')
out=$root/out/quick
rm -rf "$out"
"$viomc" sweep --preset quick --estimators "$estimators" --bound --jobs "$(nproc)" --out "$out" "$@"
report=$root/out/quick-report
rm -rf "$report"
"$viomc" report --in "$out" --out "$report"
echo "run: the report is $report/index.html (tables and findings also in $report/report.md)"
