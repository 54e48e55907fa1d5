#!/bin/bash
# The Table I study on a Slurm cluster: one array task per shard, then a merge job.
#
#   cargo build --release -p push-examples --example table1
#   jobid=$(sbatch --parsable examples/cluster/table1.slurm)
#   sbatch --dependency=afterok:"$jobid" --wrap \
#     "target/release/examples/table1 --out results --merge results/checks_shard*of8.csv"
#
# Each task runs `--shard auto/8`: its index is SLURM_ARRAY_TASK_ID minus
# SLURM_ARRAY_TASK_MIN, so --array may start at 0 or 1. The merged table equals the one
# process run (the checks are sorted by trial and time; seeds depend on the trial only).
#SBATCH --job-name=table1
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=results/table1-%A_%a.log
set -euo pipefail
mkdir -p results
exec target/release/examples/table1 --trials 500 --seed 1 --threads "${SLURM_CPUS_PER_TASK:-2}" \
    --mismatch "${MISMATCH:-paper}" --shard auto/8 --out results
