#!/usr/bin/env bash
# Submits the Table I study to Slurm: the array of shards (table1.slurm), then the merge,
# which starts only once every shard has succeeded (afterok on the array) and merges in the
# same mode, into results/ (created here: Slurm opens the jobs' log files there before they
# run).
#
#   cargo build --release -p push-examples --example table1
#   MODE=driving MISMATCH=paper examples/cluster/submit_table1.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
export MODE="${MODE:-designed}" MISMATCH="${MISMATCH:-paper}"
mkdir -p results
shards=$(sbatch --parsable --export=ALL examples/cluster/table1.slurm)
sbatch --parsable --dependency=afterok:"$shards" --job-name=table1-merge \
    --output=results/table1-merge-%j.log \
    --wrap "target/release/examples/table1 --mode $MODE --out results --merge results/${MODE}_shard*of8.csv"
echo "shards: job $shards; merge after every shard has succeeded"
