#!/usr/bin/env bash
# A sweep spread over a Slurm job array: task k of N runs `slung sweep --shard k/N`
# into its own folder; a last job (after the array) merges them.
#
#   sbatch --array=1-8 docs/sweeps/slurm-array.sh sweeps/ch3-payload-mass.toml out/sweep
#   # when the array has finished:
#   slung sweep merge out/sweep/shard-* --out out/sweep/merged
#
# or chain the merge:  jid=$(sbatch --parsable --array=1-8 docs/sweeps/slurm-array.sh F D)
#                      sbatch --dependency=afterok:$jid --wrap "slung sweep merge D/shard-* --out D/merged"
#
# SLUNG (default: target/release/slung) names the binary; build it first with
# `cargo build --release`. An interrupted task resumes where it stopped when resubmitted
# (--resume runs only the cases whose rows are missing).
#SBATCH --job-name=slung-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=slung-sweep-%A_%a.out
set -euo pipefail

sweep_file=${1:?usage: sbatch --array=1-N slurm-array.sh SWEEP.toml OUTDIR}
out_dir=${2:?usage: sbatch --array=1-N slurm-array.sh SWEEP.toml OUTDIR}
slung=${SLUNG:-target/release/slung}

k=${SLURM_ARRAY_TASK_ID:?run under sbatch --array=1-N}
# The array's size: the count if Slurm gives it, else the highest task id (--array=1-N).
n=${SLURM_ARRAY_TASK_COUNT:-${SLURM_ARRAY_TASK_MAX:?no SLURM_ARRAY_TASK_COUNT or _MAX}}
if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ]; then
    echo "slurm-array.sh: the array must be 1-N (task ids are the 1-based shard k)" >&2
    exit 2
fi

exec "$slung" sweep "$sweep_file" --out "$out_dir/shard-$k" --shard "$k/$n" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume --quiet
