#!/usr/bin/env bash
# A study across machines, on a one-node Slurm cluster this test starts on
# this machine: its own munged (a new key, its own socket), slurmctld and
# slurmd (free ports, a configuration and state in a temporary folder; the
# system's /etc/slurm and /etc/munge are not read), then a plant study in 3
# shards as one job array (docs/paper-study.md's script), merged, equal to
# the single run but the wall time. Skipped (exit 77, the reason on stdout)
# where Slurm or munge is not installed or the daemons do not start.
#   slurm_array_test.sh BIN_DIR GOLDEN_COMPARE
set -uo pipefail
bin=$(cd "$1" && pwd) compare=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source test/study_equal.sh
# Nothing of an enclosing Slurm job or of the system's configuration.
while read -r name; do unset "$name"; done < <(env | sed -n 's/^\(SLURM_[A-Z_]*\)=.*/\1/p')

skip() { echo "SKIPPED: $*"; exit 77; }
for tool in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" > /dev/null ||
    skip "$tool not found (Debian: apt-get install munge slurmctld slurmd slurm-client)"
done

work=$(mktemp -d)
chmod 700 "$work"
stop() {  # the daemons stopped (and gone: they write their state as they go), then the folder
  local pids=() pid_file
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/pid"; do
    [ -f "$pid_file" ] && pids+=("$(cat "$pid_file")")
  done
  [ -f "$work/slurm.conf" ] && SLURM_CONF="$work/slurm.conf" scontrol shutdown > /dev/null 2>&1
  [ "${#pids[@]}" -gt 0 ] && kill "${pids[@]}" 2> /dev/null
  for _ in $(seq 100); do
    kill -0 "${pids[@]}" 2> /dev/null || break
    sleep 0.1
  done
  [ "${#pids[@]}" -gt 0 ] && kill -9 "${pids[@]}" 2> /dev/null
  rm -rf "$work"
}
trap stop EXIT
logs() { for f in "$work"/*.log "$work"/munge/log; do [ -f "$f" ] && { echo "== $f"; tail -n 5 "$f"; }; done; }

# munged, as the current user (--force: as root too), on its own socket.
mkdir -m 700 "$work/munge"
mungekey --create --keyfile="$work/munge/munge.key" > /dev/null 2>&1 || skip "mungekey could not make a key"
munged --force --socket="$work/munge/sock" --key-file="$work/munge/munge.key" --log-file="$work/munge/log" \
  --pid-file="$work/munge/pid" --seed-file="$work/munge/seed" > /dev/null 2>&1 ||
  skip "munged did not start: $(tail -n 1 "$work/munge/log" 2> /dev/null)"

# Two free ports for slurmctld and slurmd.
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
me=$(id -un)
mkdir "$work/state" "$work/spool" "$work/out"
cat > "$work/slurm.conf" << CONF
ClusterName=unveiltest
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=$me
SlurmdUser=$me
AuthType=auth/munge
AuthInfo=socket=$work/munge/sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=unveil1 NodeAddr=127.0.0.1 NodeHostname=$(hostname -s) CPUs=$(nproc) State=UNKNOWN
PartitionName=unveil Nodes=unveil1 Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF" > "$work/slurmctld.out" 2>&1 || { logs; skip "slurmctld did not start"; }
slurmd -f "$SLURM_CONF" -N unveil1 > "$work/slurmd.out" 2>&1 || { logs; skip "slurmd did not start"; }
# The node is up once sinfo says it is idle (a start-up, not a timing margin of the study).
for _ in $(seq 120); do
  [ "$(sinfo -h -n unveil1 -o %t 2> /dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -n unveil1 -o %t 2> /dev/null)" = idle ] || { logs; skip "the Slurm node did not come up in 60 s"; }

# The study, once here and as a 3-task job array.
args=(--protocol plant-capsicum --scenes 3 --seed 1 --controller unveil+ --no-plots --quiet)
"$bin/unveil-study" "${args[@]}" --out "$work/single" > /dev/null || { echo "FAIL: the single run failed"; exit 1; }
cat > "$work/array.sh" << JOB
#!/bin/bash
exec "$bin/unveil-study" ${args[*]} --shard \${SLURM_ARRAY_TASK_ID}/3 --out "$work/out/part\${SLURM_ARRAY_TASK_ID}"
JOB
if ! sbatch --wait --array=1-3 --cpus-per-task=1 --time=20 --chdir="$work" --output="$work/task_%a.log" \
  "$work/array.sh" > "$work/sbatch.out" 2>&1; then
  cat "$work/sbatch.out"; logs; echo "FAIL: the job array failed"; exit 1
fi
job=$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' "$work/sbatch.out")
[ -n "$job" ] || { cat "$work/sbatch.out"; echo "FAIL: sbatch gave no job id"; exit 1; }
for k in 1 2 3; do
  [ -f "$work/out/part$k/summary.json" ] || { logs; echo "FAIL: task $k wrote no summary"; exit 1; }
  grep -q "\"index\": $k" "$work/out/part$k/summary.json" || { echo "FAIL: part $k is not shard $k"; exit 1; }
done
"$bin/unveil-study" --merge "$work"/out/part* --out "$work/merged" --no-plots > /dev/null ||
  { echo "FAIL: the merge failed"; exit 1; }
check_equal "$work/single" "$work/merged"
echo "ok: job $job, 3 array tasks on a one-node Slurm cluster, merged, equal the single run"
