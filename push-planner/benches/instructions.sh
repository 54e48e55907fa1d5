#!/usr/bin/env bash
# Instruction counts (valgrind's callgrind, Debian package `valgrind`) of a full plan and of
# Alg. 1's worst case (by our footprint rule and by the authors' occupied cells) against the obstacle count, each less the count of the same world's
# setup alone: a figure that does not depend on the machine's load. Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build -q --release -p push-planner --example instructions
bin=target/release/examples/instructions
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$@" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
echo "| layout | obstacles | full plan (M instructions) | Alg. 1 worst (M instructions) | Alg. 1 worst, authors' cells (M instructions) |"
echo "|---|---|---|---|---|"
for layout in scattered clustered; do
    for n in 100 1000 10000; do
        base=$(count --obstacles "$n" --layout "$layout" --run none)
        plan=$(count --obstacles "$n" --layout "$layout" --run plan)
        alg1=$(count --obstacles "$n" --layout "$layout" --run alg1)
        cells=$(count --obstacles "$n" --layout "$layout" --run alg1-cells)
        awk -v l="$layout" -v n="$n" -v b="$base" -v p="$plan" -v a="$alg1" -v c="$cells" \
            'BEGIN { printf "| %s | %d | %.1f | %.2f | %.2f |\n", l, n, (p - b) / 1e6, (a - b) / 1e6, (c - b) / 1e6 }'
    done
done
