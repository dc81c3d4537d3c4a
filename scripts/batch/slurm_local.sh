#!/usr/bin/env bash
# Tests the Slurm recipe against a real single-node Slurm: configures a cluster of one node
# (this machine, 2 CPUs) in a temporary folder, starts munged, slurmctld and slurmd, submits a
# tiny sweep as a job array with scripts/batch/slurm_sweep.sh, waits for the merge job, compares
# the merged sweep.csv with an unsharded sweep (wall-clock columns aside), and stops the daemons.
# Needs Debian's slurm-wlm and munge (apt-get install slurm-wlm munge) and root.
#
#   scripts/batch/slurm_local.sh            # QUADMPC: the binary (default build/quadmpc)
#
# Opt-in in the test suite: QUADMPC_TEST_SLURM=1 ctest -R Slurm
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
quadmpc=${QUADMPC:-$root/build/quadmpc}
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || { echo "slurm_local: $tool missing (apt-get install slurm-wlm munge)" >&2; exit 2; }
done
[ "$(id -u)" -eq 0 ] || { echo "slurm_local: run as root (the daemons run as root here)" >&2; exit 2; }

tmp=$(mktemp -d /tmp/quadmpc-slurm.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for f in "$tmp"/slurmctld.pid "$tmp"/slurmd.pid "$tmp"/munged.pid; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 1
  [ "${KEEP:-0}" = 1 ] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "slurm_local: $*" >&2; for l in "$tmp"/*.log; do echo "--- $l" >&2; tail -n 20 "$l" >&2; done; exit 1; }

# munge: a private key, socket and state in $tmp.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/munge.seed" ||
  fail "munged did not start"

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
cat >"$tmp/slurm.conf" <<CONF
ClusterName=quadmpc-local
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=localhost NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf

slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N localhost || fail "slurmd did not start"
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || fail "the node did not become idle (state '$state')"
echo "slurm_local: single-node cluster up ($(sinfo -h -o '%P %D %c %t'))"

sweep=(--set duration=1 --set controller.stage1.horizon=5,10 --seeds 1..2)
out=$tmp/out
QUADMPC=$quadmpc timeout 600 "$here/slurm_sweep.sh" -n 2 -w "$out/array" -- "${sweep[@]}" || fail "the job array or the merge failed"
"$quadmpc" sweep "${sweep[@]}" --jobs 2 --out "$out/whole" --quiet >/dev/null
blank() {  # sweep.csv without the wall-clock columns
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time_s" || $i ~ /^solve_time_/) w[i] = 1 }
           { for (i = 1; i <= NF; i++) printf "%s%s", (i > 1 ? "," : ""), (i in w ? "-" : $i); print "" }' "$1"
}
if diff <(blank "$out/array/sweep.csv") <(blank "$out/whole/sweep.csv") >&2; then
  echo "slurm_local: merged table equals the unsharded one ($(($(wc -l <"$out/array/sweep.csv") - 1)) runs)"
else
  fail "merged table differs from the unsharded one"
fi
