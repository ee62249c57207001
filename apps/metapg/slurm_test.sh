#!/usr/bin/env bash
# A real single-node Slurm (Debian's slurm-wlm and munge, with their own configuration in a
# temporary directory) runs scripts/slurm/metapg-workers.sbatch as a job array against a
# PostgreSQL server this test starts, beside a coordinator without workers of its own; the
# experiment finishes with the same Pareto set as on SQLite, and the array's tasks end. When
# slurmctld or slurmd cannot start here, the test says why and exits 77 (ctest's SKIP).
# Run as `slurm_test.sh path/to/metapg`.
set -u
metapg="$(realpath "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
tmp=$(mktemp -d)
chmod 755 "$tmp"
pgdir=$(mktemp -d)
daemons=()
cleanup() {
  for p in "${daemons[@]}"; do kill "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${daemons[@]}"; do kill -9 "$p" 2>/dev/null; done
  "$root/scripts/pg-test-server" stop "$pgdir" >/dev/null 2>&1
  rm -rf "$tmp"
}
trap cleanup EXIT
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }

for tool in slurmctld slurmd sbatch squeue munged; do
  command -v $tool >/dev/null || [ -x /usr/sbin/$tool ] || skip "$tool is not installed (scripts/install-deps installs slurm-wlm and munge)"
done
PATH=$PATH:/usr/sbin

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
host=$(hostname -s)
user=$(id -un)
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --socket="$tmp/munge/socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed" \
  || skip "munged does not start here: $(tail -2 "$tmp/log/munged.log" 2>/dev/null)"
daemons+=("$(cat "$tmp/munge/pid")")

cat >"$tmp/slurm.conf" <<CONF
ClusterName=metapgtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
daemons+=($!)
up=0
# as long as both daemons live (a loaded machine may take a while; a daemon that cannot
# run here exits, and only that is a skip), bounded at 2 minutes
for _ in $(seq 1 600); do
  if sinfo -h -o "%t" 2>/dev/null | grep -qE "^(idle|mix|alloc)"; then up=1; break; fi
  kill -0 "${daemons[0]}" 2>/dev/null && kill -0 "${daemons[1]}" 2>/dev/null || break
  sleep 0.2
done
[ $up -eq 1 ] || skip "Slurm did not come up here: $(tail -3 "$tmp/log/slurmctld.log" "$tmp/log/slurmd.log" "$tmp/log/"*.out 2>/dev/null | tr '\n' ' ')"
echo "Slurm is up: $(sinfo -h -o '%P %D %t %C')"

uri=$("$root/scripts/pg-test-server" start "$pgdir" $$) || fail "no PostgreSQL server"
store="$uri&experiment=slurm"
config="$here/testdata/tiny_evolution.toml"
"$metapg" evolve "$config" --out "$tmp/ref" --workers 1 >"$tmp/ref.log" 2>&1 || fail "SQLite run failed"

cd "$tmp"
job=$(METAPG="$metapg" METAPG_STORE="$store" sbatch --parsable --array=0-2 \
  --mem-per-cpu=0 --time=10:00 "$root/scripts/slurm/metapg-workers.sbatch") || fail "sbatch refused the array"
echo "submitted worker array $job"
"$metapg" evolve "$config" --out "$tmp/run" --store "$store" --workers 0 >"$tmp/run.log" 2>&1 &
coordinator=$!
daemons+=($coordinator)
while kill -0 $coordinator 2>/dev/null; do
  if [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && kill -0 $coordinator 2>/dev/null; then
    sleep 1
    kill -0 $coordinator 2>/dev/null && fail "the array's tasks ended before the experiment: $(cat "$tmp"/metapg-worker-*.log | tr '\n' ' ')"
  fi
  sleep 0.5
done
wait $coordinator || fail "coordinator exited $?: $(tail -3 "$tmp/run.log")"
for _ in $(seq 1 300); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$job")" ] || fail "the worker array is still running after the experiment finished: $(squeue -j "$job")"
cmp -s "$tmp/run/pareto.csv" "$tmp/ref/pareto.csv" || fail "the Slurm run ended with another Pareto set"
finished=$(grep -l "the experiment is finished" "$tmp"/metapg-worker-"$job"_*.log 2>/dev/null | wc -l)
[ "$finished" -eq 3 ] || fail "$finished of 3 array tasks said the experiment finished: $(cat "$tmp"/metapg-worker-*.log)"
unrecorded=$(psql "$uri" -tAq -c "select count(*) from slurm.evaluations where host = '' or isa = ''" 2>/dev/null)
[ "$unrecorded" = 0 ] || fail "$unrecorded evaluations do not record their host and ISA"
echo "worker logs: $(cat "$tmp"/metapg-worker-"$job"_*.log | tr '\n' ' ')"
echo "slurm_test: the job array ran the experiment to the same Pareto set as SQLite"
