#!/bin/bash
# The Table I study on a Slurm cluster: one array task per shard. Submit it with
# examples/cluster/submit_table1.sh, which creates results/ (Slurm opens the log files
# below before the script runs) and queues the merge after every shard, in the same mode.
#
# MODE (designed, driving or shadow) and MISMATCH (ideal, paper or a file) may be exported
# before submitting; the shards write results/<mode>_shardKof8.csv.
#
# Each task runs `--shard auto/8`: its index is SLURM_ARRAY_TASK_ID minus
# SLURM_ARRAY_TASK_MIN, so --array may start at 0 or 1. The merged table equals the one
# process run (the rows are sorted by trial; seeds depend on the trial only).
#SBATCH --job-name=table1
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=results/table1-%A_%a.log
set -euo pipefail
mkdir -p results
exec target/release/examples/table1 --mode "${MODE:-designed}" --trials 500 --seed 1 \
    --threads "${SLURM_CPUS_PER_TASK:-2}" --mismatch "${MISMATCH:-paper}" --shard auto/8 --out results
