#!/usr/bin/env bash
# A sharded `uam sweep` on Slurm: one job array task per shard, then a merge job that starts
# when every task succeeded (afterok). Each task is an ordinary resumable sweep into its own
# folder, so a failed or preempted task is rerun by submitting this script again (finished
# runs are skipped, finished shards do nothing).
#
#   deploy/slurm_sweep.sh SCENE OUT SHARDS [uam sweep options...]
#   deploy/slurm_sweep.sh scenes/paper.toml results/paper 8 --seeds 0..1000 --controller both
#
# Writes OUT/shard-K/ (K = 0..SHARDS-1), OUT/merged/ (runs.csv, sweep.json, rows/) and the
# jobs' logs in OUT/logs/. Prints the array's and the merge's job ids. Environment:
#   UAM        the uam binary (default: uam on PATH); run from the repository root (scenes
#              and robot/ are found from the working directory)
#   CPUS       CPUs per task (default 2; passed to --jobs)
#   PARTITION  partition (default: the cluster's default)
#   SBATCH_ARGS  more sbatch options (e.g. "--time=04:00:00 --mem=2G")
set -euo pipefail

if [ $# -lt 3 ]; then
  sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
scene=$1
out=$2
shards=$3
shift 3
UAM=${UAM:-uam}
CPUS=${CPUS:-2}
case "$shards" in
  '' | *[!0-9]* | 0) echo "error: SHARDS must be a whole number >= 1" >&2; exit 2 ;;
esac
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
extra=$(printf ' %q' "$@")
part=()
[ -n "${PARTITION:-}" ] && part=(--partition "$PARTITION")
# shellcheck disable=SC2086
array=$(sbatch --parsable "${part[@]}" ${SBATCH_ARGS:-} \
  --job-name=uam-sweep --array="0-$((shards - 1))" --cpus-per-task="$CPUS" \
  --chdir="$PWD" --output="$out/logs/shard-%a.out" \
  --wrap="exec $(printf %q "$UAM") sweep $(printf %q "$scene") --out $(printf %q "$out")/shard-\$SLURM_ARRAY_TASK_ID --shard \$SLURM_ARRAY_TASK_ID/$shards --jobs $CPUS$extra")
array=${array%%;*}
dirs=""
for ((k = 0; k < shards; k++)); do dirs+=" $(printf %q "$out/shard-$k")"; done
# shellcheck disable=SC2086
merge=$(sbatch --parsable "${part[@]}" ${SBATCH_ARGS:-} \
  --job-name=uam-sweep-merge --dependency="afterok:$array" --cpus-per-task=1 \
  --chdir="$PWD" --output="$out/logs/merge.out" \
  --wrap="exec $(printf %q "$UAM") sweep-merge --out $(printf %q "$out/merged")$dirs")
merge=${merge%%;*}
echo "$array $merge"
