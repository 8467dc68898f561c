#!/usr/bin/env bash
# Proves deploy/slurm_sweep.sh on a real single-node Slurm: installs Debian's slurm-wlm and
# munge (as root), starts munged, slurmctld and slurmd on this machine with a minimal
# slurm.conf written here, submits a small sharded sweep as a job array plus its merge job,
# waits for them, runs the same sweep unsharded, and compares the two runs.csv (the timing
# column real_time_factor excepted). Prints PASS and exits 0 when they are equal.
#
#   deploy/check_slurm.sh [WORKDIR]      (default WORKDIR: /tmp/uam-check-slurm)
#
# Not run by CI (it installs system packages and starts daemons). Run from the repository
# root; it builds the release binary first (or uses $UAM). The daemons it started are stopped
# at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/uam-check-slurm}
shards=3
sweep_args=(--seeds 0..4 --controller both --engine analytic --duration 5)

if [ "$(id -u)" != 0 ]; then
  echo "error: run as root (it installs packages and starts the Slurm daemons)" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  apt-get update -qq
  apt-get install -y -qq slurm-wlm munge > /dev/null
fi

if [ -z "${UAM:-}" ]; then
  cargo build --release -q -p uam-cli
  target=$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
  UAM=$target/release/uam
fi
export UAM
"$UAM" --version

rm -rf "$work"
mkdir -p "$work"
host=$(hostname -s)
cpus=$(nproc)

# munge: a key, then the daemon as the munge user.
if [ ! -s /etc/munge/munge.key ]; then
  if command -v mungekey > /dev/null; then
    mungekey --create --force
  else
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
  fi
fi
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge
started=()
own_munged=""
if ! pgrep -x munged > /dev/null; then
  runuser -u munge -- /usr/sbin/munged
  own_munged=$(cat /run/munge/munged.pid 2> /dev/null || true)
fi
munge -n | unmunge > /dev/null

# Slurm: one node (this machine) in one partition, everything as root, no accounting.
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat > /etc/slurm/slurm.conf << EOF
ClusterName=uamcheck
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1024 State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
cleanup() {
  for p in "${started[@]}" $own_munged; do kill "$p" 2> /dev/null || true; done
}
trap cleanup EXIT
/usr/sbin/slurmctld -D -c > "$work/slurmctld.out" 2>&1 &
started+=($!)
/usr/sbin/slurmd -D > "$work/slurmd.out" 2>&1 &
started+=($!)
for _ in $(seq 60); do
  if sinfo -h -o %t 2> /dev/null | grep -qE '^(idle|mix|alloc)'; then break; fi
  sleep 1
done
sinfo
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || {
  echo "FAIL: the node did not come up" >&2
  tail -20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2
  exit 1
}

# The sharded sweep on Slurm.
ids=$(CPUS=1 deploy/slurm_sweep.sh scenes/paper.toml "$work/slurm" "$shards" "${sweep_args[@]}")
echo "submitted: job array and merge job $ids"
read -r array merge <<< "$ids"
for _ in $(seq 600); do
  if [ -z "$(squeue -h -j "$array,$merge" 2> /dev/null)" ]; then break; fi
  sleep 1
done
squeue
for f in "$work"/slurm/logs/*.out; do
  echo "--- $f"
  cat "$f"
done
[ -s "$work/slurm/merged/runs.csv" ] || {
  echo "FAIL: no merged runs.csv" >&2
  exit 1
}

# The same sweep unsharded, here.
"$UAM" sweep scenes/paper.toml --out "$work/local" --jobs "$cpus" "${sweep_args[@]}"
strip() { sed 's/,[^,]*$//' "$1"; }
if diff <(strip "$work/slurm/merged/runs.csv") <(strip "$work/local/runs.csv") > "$work/diff.txt"; then
  rows=$(($(wc -l < "$work/local/runs.csv") - 1))
  echo "PASS: the Slurm array's merged runs.csv equals the unsharded sweep's ($rows runs, $shards shards; real_time_factor excepted)"
else
  echo "FAIL: the tables differ:" >&2
  head -20 "$work/diff.txt" >&2
  exit 1
fi
