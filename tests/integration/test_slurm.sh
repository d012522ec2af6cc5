#!/usr/bin/env bash
# The Slurm backend end to end on a one-node cluster started here: munge and
# slurmctld/slurmd on localhost with private state, spool, socket and log
# directories, a 4-run campaign submitted as a job array, the manifest and
# files checked, and the same runs reproduced locally. Every daemon started
# is stopped by its PID on exit, also when the test fails.
#   tests/integration/test_slurm.sh WOLF_BINARY PROJECT_DIR
set -uo pipefail
wolf=$1 project=$2
for tool in munged mungekey slurmctld slurmd sbatch squeue; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not installed (scripts/setup.sh installs slurm-wlm and munge)"; exit 1; }
done
if [[ $(id -u) -ne 0 ]]; then
  echo "SKIP: the one-node cluster runs its daemons as root"
  exit 77
fi
run=$(mktemp -d /tmp/wolf_slurm.XXXXXX)
chmod 755 "$run"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  rm -rf "$run"
}
trap cleanup EXIT

mkdir -p "$run/munge" "$run/state" "$run/spool" "$run/log"
chmod 755 "$run/munge"
mungekey --create --keyfile="$run/munge/munge.key" >/dev/null 2>&1 || mungekey -c -k "$run/munge/munge.key"
chmod 600 "$run/munge/munge.key"
munged -F --force --socket="$run/munge/munge.socket" --key-file="$run/munge/munge.key" \
  --pid-file="$run/munge/munged.pid" --log-file="$run/log/munged.log" \
  --seed-file="$run/munge/munge.seed" >"$run/log/munged.out" 2>&1 &
pids+=($!)

memory_mb=$(( $(awk '/MemTotal/ { print $2 }' /proc/meminfo) / 1024 / 2 ))
conf="$run/slurm.conf"
cat >"$conf" <<CONF
ClusterName=wolftest
SlurmctldHost=localhost
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$run/munge/munge.socket
StateSaveLocation=$run/state
SlurmdSpoolDir=$run/spool
SlurmctldPidFile=$run/slurmctld.pid
SlurmdPidFile=$run/slurmd.pid
SlurmctldLogFile=$run/log/slurmctld.log
SlurmdLogFile=$run/log/slurmd.log
SlurmctldPort=$((20000 + RANDOM % 10000))
SlurmdPort=$((30000 + RANDOM % 10000))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MailProg=/bin/true
NodeName=localhost CPUs=$(nproc) RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
for _ in $(seq 50); do [[ -S $run/munge/munge.socket ]] && break; sleep 0.1; done
slurmctld -D -f "$conf" >"$run/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$conf" >"$run/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 0.1
done
sinfo -h -o %T | grep -q idle || { echo "FAIL: the node did not come up"; tail -5 "$run"/log/*.log; exit 1; }

failures=0
out="$run/campaign"
"$project/scripts/montecarlo.sh" -b slurm -s "$project/scenarios/formation_demo.yaml" -n 4 \
  -o "$out" -m propagate -S 9 -w "$wolf" -- --set output.dt_s=60 \
  --set disturbance.fraction_of_control=0.03 --set disturbance.interval_s=10 || {
  echo "FAIL: the Slurm campaign failed"
  cat "$out"/slurm_*.out "$out"/propagate/*.log 2>/dev/null | tail -5
  failures=$((failures + 1))
}
manifest="$out/manifest.csv"
ok=$(grep -c ",propagate,ok," "$manifest" 2>/dev/null || true)
if [[ $ok -ne 4 ]]; then
  echo "FAIL: the manifest lists $ok of 4 runs ok"
  cat "$manifest"
  failures=$((failures + 1))
fi
ls "$out"/slurm_*_{0,1,2,3}.out >/dev/null 2>&1 || { echo "FAIL: not one Slurm task per run"; failures=$((failures + 1)); }
# Each run is reproducible alone: the same seed on this machine, no Slurm.
seed=$((9 * 1000003 + 2))
"$wolf" run "$project/scenarios/formation_demo.yaml" --mode propagate --seed "$seed" --quiet \
  -o "$run/alone.h5" --set output.dt_s=60 \
  --set disturbance.fraction_of_control=0.03 --set disturbance.interval_s=10
if ! h5diff --exclude-path /run "$run/alone.h5" "$out/propagate/run_2.h5" >/dev/null; then
  echo "FAIL: run 2 of the Slurm campaign differs from the same seed run alone"
  failures=$((failures + 1))
fi
if [[ $failures -eq 0 ]]; then echo "slurm backend: all checks passed"; fi
[[ $failures -eq 0 ]]
