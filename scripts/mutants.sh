#!/usr/bin/env bash
# Mutation testing: plants each one-line bug of a list in a scratch copy of the checkout, one at
# a time, rebuilds (incrementally), runs the suite without the slow Slurm/report/Python tests and
# reports whether some test failed (killed), none did (survived) or the mutant did not compile.
# Not part of CI: each mutant costs a rebuild and a suite run (hours for the whole list on 2
# cores). See docs/testing.md.
# Usage: scripts/mutants.sh [--list FILE] [--only N,M,...] [--jobs J]
#   --list FILE  mutant list (default tests/mutants.txt): one mutant a line, TAB-separated
#                file, pattern, replacement, why; blank lines and lines starting with # ignored
#   --only N,M   run only these mutants (1-based numbers among the list's mutants; N-M ranges)
#   --jobs J     build and ctest parallelism (default: nproc)
# Environment: VIOMC_MUTANTS_DIR (scratch folder, default /tmp/viomc-mutants; holds src/ and
#   build/, reused by the next run), VIOMC_MUTANT_TIMEOUT (per-test ctest timeout, s, default 900),
#   VIOMC_MUTANTS_SKIP_BASELINE=1 (do not first check that the unmutated copy passes).
# Exit status: 0 when the run finished (whatever survived), 2 for bad arguments, 1 when the
# unmutated copy does not build or fails its tests.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

usage() { sed -n '7,11s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"; }
bad() {
  echo "mutants: $*" >&2
  usage >&2
  exit 2
}

list=$root/tests/mutants.txt
only=""
jobs=$(nproc)
while (($#)); do
  case $1 in
    --list) (($# >= 2)) || bad "--list needs a file"; list=$2; shift 2 ;;
    --only) (($# >= 2)) || bad "--only needs N,M,..."; only=$2; shift 2 ;;
    --jobs) (($# >= 2)) || bad "--jobs needs a number"; jobs=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) bad "unknown argument '$1'" ;;
  esac
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || bad "--jobs must be a positive integer (got '$jobs')"
[ -f "$list" ] || bad "no list file '$list'"
list=$(cd "$(dirname "$list")" && pwd)/$(basename "$list")
[[ -z $only || $only =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] ||
  bad "--only must be numbers or ranges separated by commas (got '$only')"

scratch=${VIOMC_MUTANTS_DIR:-/tmp/viomc-mutants}
timeout=${VIOMC_MUTANT_TIMEOUT:-900}
src=$scratch/src
build=$src/build  # inside the copy, as in the checkout, so ccache hits its objects
tool="python3 $root/scripts/mutants_tool.py"

# Validate the list and the selection before any build (exit 2 on a malformed list).
$tool check "$list" "$only" || exit 2
mapfile -t selected < <($tool select "$list" "$only")

mkdir -p "$scratch"
echo "mutants: syncing tracked files of $root into $src"
(cd "$root" && git ls-files -z) | $tool sync "$root" "$src"

export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
export CCACHE_BASEDIR=$src  # as scripts/setup.sh: paths relative to the checkout share the cache
log=$scratch/log
mkdir -p "$log"
tests_excluded='slurm|ReportCommand|ReportScript|viomc_evo_agreement'
# The long Monte-Carlo tests (~530 of the suite's ~780 s on the loaded 2-core machine) run in a
# second pass, only when every other test passed: most mutants are killed by a unit test, and
# ctest runs in declaration order, which puts the estimators' factor tests after the EKF trials.
tests_slow='SwfTrials\.TenTrials|EkfTrials\.|EstimatorContract\.GrossCorruption'

build_copy() {
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DVIOMC_BUILD_BENCH=OFF >/dev/null &&
    cmake --build "$build" -j"$jobs" -- --no-print-directory
}
# Runs the suite in two passes (the slow tests last); prints the first failing test's name
# (empty when all pass).
run_suite() {
  local out=$1
  (cd "$build" && ctest -E "$tests_excluded|$tests_slow" --stop-on-failure --timeout "$timeout" \
    -j"$jobs" --output-on-failure) >"$out" 2>&1 || true
  if grep -q '100% tests passed' "$out"; then
    (cd "$build" && ctest -R "$tests_slow" -E "$tests_excluded" --stop-on-failure \
      --timeout "$timeout" -j"$jobs" --output-on-failure) >>"$out" 2>&1 || true
  fi
  grep -m1 -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+: .*\*\*\*' "$out" |
    sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: ([^ ]+) .*/\1/' || true
}
# True when both passes of run_suite ran and passed every test.
suite_passed() { [ "$(grep -c '100% tests passed' "$1")" -eq 2 ]; }

echo "mutants: building the unmutated copy in $build"
build_copy >"$log/base-build.txt" 2>&1 || { echo "mutants: the unmutated copy does not build (see $log/base-build.txt)" >&2; exit 1; }
if [ "${VIOMC_MUTANTS_SKIP_BASELINE:-0}" = 1 ]; then
  echo "mutants: VIOMC_MUTANTS_SKIP_BASELINE=1: not running the suite on the unmutated copy"
else
  echo "mutants: running the suite on the unmutated copy"
  first=$(run_suite "$log/base-test.txt")
  if [ -n "$first" ] || ! suite_passed "$log/base-test.txt"; then
    echo "mutants: the unmutated copy fails its tests (${first:-see log}; $log/base-test.txt)" >&2
    exit 1
  fi
fi

current=""  # the file a mutant is planted in, restored on any exit
restore() { [ -z "$current" ] || $tool restore "$scratch" "$current"; current=""; }
trap restore EXIT
trap 'restore; exit 130' INT TERM

results=$scratch/results.tsv
: >"$results"
for row in "${selected[@]}"; do
  IFS=$'\t' read -r number file _ <<<"$row"
  start=$SECONDS
  if ! $tool apply "$list" "$number" "$scratch"; then
    printf '%s\t%s\tstale\t-\t0\n' "$number" "$file" >>"$results"
    echo "mutant $number ($file): stale (pattern not found exactly once)"
    continue
  fi
  current=$file
  if ! build_copy >"$log/$number-build.txt" 2>&1; then
    outcome=build-failed killer=-
  else
    killer=$(run_suite "$log/$number-test.txt")
    if [ -n "$killer" ]; then
      outcome=killed
    elif suite_passed "$log/$number-test.txt"; then
      outcome=survived killer=-
    else
      outcome=killed killer="(ctest: see $log/$number-test.txt)"
    fi
  fi
  restore
  printf '%s\t%s\t%s\t%s\t%s\n' "$number" "$file" "$outcome" "$killer" $((SECONDS - start)) \
    >>"$results"
  by=""
  [ "$outcome" != killed ] || by=" by $killer"
  echo "mutant $number ($file): $outcome$by ($((SECONDS - start)) s)"
done

$tool report "$results"
