#!/usr/bin/env bash
# Issue 21's study, run across working sessions on machines that do not keep files between them:
# three sweeps, resumed from checkpoints kept in the repository (data/paper-study/, xz-compressed).
#   paper      viomc sweep --preset paper --estimators ekf,swf --bound           (100 trials)
#   insertion  viomc sweep --preset noise --estimators ekf --variant ekf-xivo=... (100 trials; the
#              XIVO-style insertion next to the joint one, paired: the ekf rows are the paper's)
#   batch      viomc sweep --preset noise --estimators batch --trials 20 --bound (the paper's
#              first 20 trials of each noise setting: paired with its ekf and swf rows)
# Usage: scripts/paper_study.sh [run|save|restore|status] [--jobs J] [--save-every MIN] [SWEEP...]
#   run     (default) set up and build, restore each sweep's checkpoints from data/paper-study/
#           into out/paper-study/ where the folder is missing, then run the sweeps in turn, each
#           with --resume when its folder exists (a stop loses only the trials in flight);
#           --save-every MIN also saves every MIN minutes while the sweeps run, and once at
#           the end (default 0: never; a session's stop then loses everything since the last
#           save by hand). run builds the program alone.
#   save    compress every sweep's manifest.json and state/ into data/paper-study/ (commit them;
#           a checkpoint not changed since its saved copy is left as it is)
#   restore only the restoring step of run (e.g. to resume by hand or to read a partial run)
#   status  the settings each sweep has finished
# SWEEP... (paper, insertion, batch) picks the sweeps of any command, and run's order (default:
# all three in that order).
# The trials are reproducible bit for bit only by the same estimator code: run refuses to resume
# a sweep whose manifest names a commit from which the trial code (core, simulation, estimators,
# evaluation, and the trial runner, metrics, bound, presets and sums of experiments/) differs.
# Environment: VIOMC_STUDY_OUT (default out/paper-study), VIOMC_STUDY_DATA (default
#   data/paper-study), VIOMC_BUILD_DIR (default build/).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${VIOMC_STUDY_OUT:-$root/out/paper-study}
data=${VIOMC_STUDY_DATA:-$root/data/paper-study}
viomc=${VIOMC_BUILD_DIR:-$root/build}/experiments/viomc
command=run
jobs=$(nproc)
save_every=0
chosen=()
while (($#)); do
  case $1 in
    run | save | restore | status) command=$1 ;;
    --jobs) jobs=${2:?--jobs needs a value}; shift ;;
    --save-every)
      save_every=${2:?--save-every needs a value}
      [[ $save_every =~ ^[0-9]+$ ]] || {
        echo "paper_study.sh: --save-every '$save_every': a whole number of minutes" >&2
        exit 2
      }
      shift ;;
    paper | insertion | batch) chosen+=("$1") ;;
    *) echo "paper_study.sh: unknown argument '$1' (run, save, restore, status, --jobs J," \
            "--save-every MIN, paper, insertion, batch)" >&2
       exit 2 ;;
  esac
  shift
done

names=(paper insertion batch)
((${#chosen[@]})) && names=("${chosen[@]}")
arguments() {
  case $1 in
    paper) echo "--preset paper --estimators ekf,swf --bound" ;;
    insertion) echo "--preset noise --estimators ekf,ekf-xivo --trials 100" \
                    "--variant ekf-xivo=ekf:ekf.insertion=subfilter,ekf.candidate-order=confident" ;;
    batch) echo "--preset noise --estimators batch --trials 20 --bound" ;;
  esac
}
trial_code=(core simulation estimators evaluation experiments/trial_runner.cc
            experiments/trial_runner.h experiments/trial_metrics.cc experiments/trial_metrics.h
            experiments/cramer_rao.cc experiments/cramer_rao.h experiments/sweep_presets.cc
            experiments/exact_sums.cc experiments/checkpoint.cc)

case $command in
  save)
    # A save cut off (the sweep stopped by hand, pkill) removes its own temporary files.
    trap 'rm -f "$data"/*/manifest.json.tmp-$$ "$data"/*/state/*.tmp-$$' EXIT
    for name in "${names[@]}"; do
      [ -f "$out/$name/manifest.json" ] || continue
      mkdir -p "$data/$name/state"
      # Each file through a temporary one and a rename, so a save cut off (or two at once)
      # leaves the last complete copy.
      cp "$out/$name/manifest.json" "$data/$name/manifest.json.tmp-$$"
      mv "$data/$name/manifest.json.tmp-$$" "$data/$name/manifest.json"
      for f in "$out/$name"/state/setting-*.txt; do
        [ -f "$f" ] || continue
        target=$data/$name/state/$(basename "$f").xz
        # Unchanged since its last save (a finished setting): ~3 s of a core saved per file.
        # The saved copy carries the checkpoint's time as read before compressing it (not the
        # save's), so a checkpoint that the sweep replaces meanwhile is newer and saved again.
        [ -f "$target" ] && ! [ "$f" -nt "$target" ] && continue
        stamp=$(stat -c %y "$f")
        xz -9 -c "$f" > "$target.tmp-$$" && touch -d "$stamp" "$target.tmp-$$" &&
          mv "$target.tmp-$$" "$target"
      done
      saved=("$data/$name"/state/*.xz)
      echo "save: $name: ${#saved[@]} settings' checkpoints in $data/$name"
    done
    exit 0 ;;
  status)
    for name in "${names[@]}"; do
      dir=$out/$name
      [ -d "$dir/state" ] || { echo "$name: not started"; continue; }
      for f in "$dir"/state/setting-*.txt; do
        [ -f "$f" ] || continue
        echo "$name: $(basename "$f" .txt): $(sed -n 's/^rows //p' "$f") rows"
      done
    done
    exit 0 ;;
esac

restore() {
  local name=$1 dir=$out/$1 f restored
  if [ ! -d "$dir" ] && [ -f "$data/$name/manifest.json" ]; then
    mkdir -p "$dir/state"
    cp "$data/$name/manifest.json" "$dir/"
    for f in "$data/$name"/state/*.xz; do
      [ -f "$f" ] || continue
      restored=$dir/state/$(basename "$f" .xz)
      xz -d -c "$f" > "$restored"
      touch -r "$f" "$restored"  # as old as its saved copy: save skips it
    done
    echo "paper_study.sh: $name restored from $data/$name into $dir"
  fi
}
if [ "$command" = restore ]; then
  for name in "${names[@]}"; do restore "$name"; done
  exit 0
fi

VIOMC_BUILD_TARGETS=viomc "$root/scripts/setup.sh"
if ((save_every > 0)); then
  (while sleep $((save_every * 60)); do "$0" save "${names[@]}"; done) &
  saver=$!
  trap 'kill "$saver" 2>/dev/null; "$0" save "${names[@]}"' EXIT
fi
for name in "${names[@]}"; do
  dir=$out/$name
  restore "$name"
  resume=()
  if [ -f "$dir/manifest.json" ]; then
    commit=$(sed -n 's/.*"git_commit": "\([0-9a-f]*\)".*/\1/p' "$dir/manifest.json")
    if [ -n "$commit" ] && ! git -C "$root" diff --quiet "$commit" HEAD -- "${trial_code[@]}"; then
      echo "paper_study.sh: $dir was started at $commit, and the trial code has changed since" \
           "(git diff $commit HEAD -- ${trial_code[*]}): its trials would not be the same" >&2
      exit 2
    fi
    resume=(--resume)
  fi
  # shellcheck disable=SC2046
  "$viomc" sweep $(arguments "$name") --jobs "$jobs" --progress lines --out "$dir" "${resume[@]}"
done
echo "paper_study.sh: ${names[*]} complete in $out"
