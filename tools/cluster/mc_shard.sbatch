#!/usr/bin/env bash
# One shard of the Monte Carlo as a task of a Slurm job array (tools/cluster/mc_slurm submits
# it with the merge after it):
#   sbatch --array=1-N [--cpus-per-task=T] mc_shard.sbatch N FLEET_MONTE_CARLO OUT_DIR [OPTIONS...]
# Task k runs `FLEET_MONTE_CARLO --shard k/N --out OUT_DIR/shards/k --jobs T OPTIONS` (T from
# --cpus-per-task, default 1). OUT_DIR must be on a filesystem every node sees.
#SBATCH --job-name=fleet-mc-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=fleet-mc-shard-%A_%a.log
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: sbatch --array=1-N mc_shard.sbatch N FLEET_MONTE_CARLO OUT_DIR [OPTIONS...]" >&2; exit 2; }
shards=$1 bin=$2 out=$3
shift 3
k=${SLURM_ARRAY_TASK_ID:?not inside a Slurm job array (sbatch --array=1-$shards)}
[ "$k" -ge 1 ] && [ "$k" -le "$shards" ] || { echo "mc_shard: array task $k is not in 1..$shards" >&2; exit 2; }
exec "$bin" --shard "$k/$shards" --out "$out/shards/$k" --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
