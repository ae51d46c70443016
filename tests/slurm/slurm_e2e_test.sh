#!/usr/bin/env bash
# End-to-end test of experiments/slurm/viomc-slurm on a real single-node Slurm cluster on
# localhost: install the Debian packages if missing, start munged, slurmctld and slurmd, run a
# tiny sweep as a 4-task array plus merge, check the merged folder against the same sweep run
# locally, then make one shard fail, check the merge does not run and the failure names the
# shard, resubmit it, and check again. Daemons are stopped by their PIDs on exit.
# Usage: slurm_e2e_test.sh PATH/TO/viomc
set -euo pipefail
viomc=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
slurm_tool=$here/../../experiments/slurm/viomc-slurm
passed=0
failed=0
check() {  # check NAME COMMAND...
  local name=$1
  shift
  if "$@"; then
    echo "ok: $name"
    passed=$((passed + 1))
  else
    echo "FAILED: $name"
    failed=$((failed + 1))
  fi
}

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  echo "installing slurmctld slurmd slurm-client munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get -o DPkg::Lock::Timeout=600 update -q >/dev/null
  apt-get -o DPkg::Lock::Timeout=600 install -y -q --no-install-recommends \
    slurmctld slurmd slurm-client munge >/dev/null
fi

work=$(mktemp -d /tmp/viomc-slurm-test.XXXXXX)
pids=()
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; --i)); do kill "${pids[$i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  [ -n "${VIOMC_KEEP_SLURM_TEST-}" ] || rm -rf "$work"
}
trap cleanup EXIT

# munge: its run folder does not exist without systemd.
mkdir -p /run/munge
chown munge:munge /run/munge
chmod 0755 /run/munge
if [ ! -f /etc/munge/munge.key ]; then mungekey --create >/dev/null; fi
chown munge:munge /etc/munge/munge.key
chmod 0400 /etc/munge/munge.key
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  setpriv --reuid=munge --regid=munge --init-groups /usr/sbin/munged -F &
  pids+=($!)
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi

mkdir -p "$work/state" "$work/spool" "$work/log"
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=viomc-test
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
DependencyParameters=kill_invalid_depend
SchedulerParameters=sched_min_interval=100000
NodeName=ci-node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -c -f "$SLURM_CONF" >"$work/log/slurmctld.stdout" 2>&1 &
pids+=($!)
slurmd -D -N ci-node -f "$SLURM_CONF" >"$work/log/slurmd.stdout" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  [ "$(sinfo -h -o %T 2>/dev/null | head -n 1)" = "idle" ] && break
  sleep 0.2
done
[ "$(sinfo -h -o %T | head -n 1)" = "idle" ] || { echo "the node did not come up"; cat "$work/log/"*; exit 1; }

# With a variant of the EKF, so that variants are shown to reach every shard the same way.
sweep=(--preset tiny --estimators ekf,ekf-f8 --variant ekf-f8=ekf:ekf.max-features=8 --trials 4
       --duration 2 --jobs 1 --progress quiet)

wait_for() {  # wait_for JOBID... : until squeue lists none of them (at most 5 minutes)
  local ids
  ids=$(IFS=,; echo "$*")
  for _ in $(seq 1500); do
    [ -z "$(squeue -h -j "$ids" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  echo "jobs $ids did not finish"
  return 1
}

# Every file of the merged sweep must equal the local run's, but the two that hold wall times:
# timings.csv and the resume checkpoints under state/.
same_as_local() {
  diff -r -q --exclude=timings.csv --exclude=state "$work/local" "$1"
}

"$viomc" sweep "${sweep[@]}" --out "$work/local" >/dev/null

# 1. Four shards and a merge.
out=$("$slurm_tool" submit --shards 4 --out "$work/cluster" --viomc "$viomc" --time 10 -- "${sweep[@]}")
echo "$out"
source "$work/cluster/slurm/jobs"
wait_for "$array" "$merge"
check "array tasks completed" bash -c "\"$slurm_tool\" status \"$work/cluster\""
check "merged sweep equals the local run" same_as_local "$work/cluster/merged"

# 2. A shard that fails: the merge is not run, status names the shard, a resubmit completes it.
flag=$work/fail-shard-2
touch "$flag"
cat >"$work/flaky-viomc" <<WRAP
#!/usr/bin/env bash
if [ "\${SLURM_ARRAY_TASK_ID-}" = 2 ] && [ -e "$flag" ]; then echo "shard 2 made to fail" >&2; exit 7; fi
exec "$viomc" "\$@"
WRAP
chmod +x "$work/flaky-viomc"
"$slurm_tool" submit --shards 4 --out "$work/flaky" --viomc "$work/flaky-viomc" -- "${sweep[@]}" >/dev/null
unset array merge
source "$work/flaky/slurm/jobs"
wait_for "$array" "$merge"
check "the merge did not run" test ! -e "$work/flaky/merged"
status=$("$slurm_tool" status "$work/flaky" || true)
echo "$status"
check "status names the failed shard" grep -q "shard 2 (job ${array}_2): FAILED 7:0" <<<"$status"
check "status says how to resubmit it" grep -q "resubmit $work/flaky --shard 2" <<<"$status"
rm -f "$flag"
resub=$("$slurm_tool" resubmit "$work/flaky" --shard 2)
echo "$resub"
unset merge
declare -A resubmitted=()
source "$work/flaky/slurm/jobs"
wait_for "${resubmitted[2]}" "$merge"
check "after the resubmit the merge ran and equals the local run" same_as_local "$work/flaky/merged"

# 3. Bad input: exit 2 with one line.
bad() {  # bad EXPECTED_TEXT COMMAND...
  local text=$1 err code
  shift
  err=$("$@" 2>&1 >/dev/null) && code=0 || code=$?
  [ "$code" = 2 ] && [ "$(printf '%s\n' "$err" | wc -l)" = 1 ] && grep -q -- "$text" <<<"$err" ||
    { echo "  exit $code: $err"; return 1; }
}
check "--shards 0" bad "--shards" "$slurm_tool" submit --shards 0 --out "$work/bad1" --viomc "$viomc" -- "${sweep[@]}"
check "no sbatch on PATH" bad "needs Slurm" env PATH=/nonexistent /bin/bash "$slurm_tool" submit --shards 2 --out "$work/bad2" --viomc "$viomc" -- "${sweep[@]}"
check "a partition that does not exist" bad "invalid partition" "$slurm_tool" submit --shards 2 --partition nope --out "$work/bad3" --viomc "$viomc" -- "${sweep[@]}"
check "the refused submission left no folder" test ! -e "$work/bad3"

echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
