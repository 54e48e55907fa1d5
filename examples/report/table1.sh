#!/usr/bin/env bash
# Table I from one command: every `table1` run whose figures README.md and docs/ show, with
# the options they name, writing each committed chart and one Markdown file of every
# table the runs print (progress, timing and file lines left out: they vary by machine).
#
#   examples/report/table1.sh full docs      # about 2 h on 2 cores: docs/*.svg and
#                                            # docs/table1_tables.md, as committed
#   examples/report/table1.sh small OUT      # the same runs at a few trials each
#   examples/report/table1.sh check          # small, compared with examples/report/
#                                            # table1-small/ (CI): fails when the code no
#                                            # longer produces the committed small figures
#   examples/report/table1.sh full docs 1,4  # runs 1 and 4 only (numbered as below): the
#                                            # other runs' sections of OUT/table1_tables.md
#                                            # and their charts are kept as they are
#
# Every run is seeded and bounded by iterations, so the same commit gives the same bytes
# on any machine and thread count; each chart names its command and commit.
set -euo pipefail
cd "$(dirname "$0")/../.."
size=${1:?usage: table1.sh full|small OUT, or check}
if [ "$size" = check ]; then
    fresh=$(mktemp -d)
    "$0" small "$fresh" > /dev/null
    committed=examples/report/table1-small
    # The charts name their commit; everything else must be the same bytes.
    same() { diff <(sed -E 's/ · commit [0-9a-f]+(-dirty)?//' "$1") \
        <(sed -E 's/ · commit [0-9a-f]+(-dirty)?//' "$2"); }
    status=0
    if [ "$(ls "$committed")" != "$(ls "$fresh")" ]; then
        echo "table1 report: the files differ from $committed" >&2
        status=1
    fi
    for f in "$committed"/*; do
        if ! same "$f" "$fresh/$(basename "$f")" > /dev/null; then
            echo "table1 report: $(basename "$f") is no longer what the code produces" >&2
            status=1
        fi
    done
    if [ $status != 0 ]; then
        echo "regenerate with: examples/report/table1.sh small $committed" \
            "(and the full figures with: examples/report/table1.sh full docs)" >&2
    fi
    rm -rf "$fresh"
    exit $status
fi
out=${2:?usage: table1.sh full|small OUT [RUNS], or check}
only=${3:-}
case "$size" in
full) driving=100 authors=200 designed=500 sensitivity=150 heldout=500 shadow=40 ;;
small) driving=2 authors=2 designed=3 sensitivity=2 heldout=2 shadow=1 ;;
*) echo "size must be full or small" >&2 && exit 2 ;;
esac
cargo build --release --locked -q -p push-examples --example table1
bin=target/release/examples/table1
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
# Tables and charts are gathered here and written to OUT only once every run is done, so
# that the checkout stays as committed while the runs read its state: each chart then
# names its commit without "-dirty" when OUT is the committed docs/.
mkdir -p "$runs/charts"
tables="$runs/tables.md"
if [ -n "$only" ]; then
    [ -f "$out/table1_tables.md" ] ||
        { echo "$out/table1_tables.md is needed to keep the runs not in $only" >&2; exit 2; }
    cp "$out/table1_tables.md" "$runs/previous.md"
fi
echo "# Table I: every table, as \`examples/report/table1.sh $size\` printed it" > "$tables"
n=0
# run CHARTS -- ARGS: one table1 run; CHARTS (comma-separated, may be empty) are the
# charts of it that are committed, copied to OUT.
run() {
    local charts=$1
    shift 2
    n=$((n + 1))
    local dir="$runs/$n"
    if [ -n "$only" ] && [[ ",$only," != *",$n,"* ]]; then
        # Kept: the n-th section as it was, less the blank line that opens the next one.
        printf '\n' >> "$tables"
        local last
        last=$(grep -c '^## `table1 ' "$runs/previous.md")
        awk -v n="$n" '/^## `table1 /{k++} k==n' "$runs/previous.md" |
            if [ "$n" -lt "$last" ]; then sed '$d'; else cat; fi >> "$tables"
        return
    fi
    printf '\n## `table1 %s`\n\n' "$*" >> "$tables"
    "$bin" "$@" --out "$dir" > "$dir.out"
    grep -Ev 'ETA|^wrote |thread\(s\) in ' "$dir.out" >> "$tables"
    # The run's time is left out of the tables (it varies by machine), shown here instead.
    grep -E 'thread\(s\) in ' "$dir.out" | sed "s|^|run $n: |" >&2 || true
    local chart
    for chart in ${charts//,/ }; do
        cp "$dir/$chart" "$runs/charts/$chart"
    done
}
run table1_driving.svg,sensitivity_driving.svg -- \
    --mode driving --trials "$driving" --mismatch paper --sensitivity
run table1_driving_authors-mpc.svg -- \
    --mode driving --trials "$authors" --mismatch paper --mpc-rule authors
run "" -- --mode driving --trials "$driving" --mismatch paper --cells-distance 0.2
# The sensitivity table's other settings, one run each.
run "" -- --mode driving --trials "$driving" --mismatch paper --control-horizon 25
run "" -- --mode driving --trials "$driving" --mismatch paper --control-horizon 0
run "" -- --mode driving --trials "$driving" --mismatch paper --mpc-tolerance 0.03
run "" -- --mode driving --trials "$driving" --mismatch examples/mismatch/heading-noise.json
run table1_designed.svg,curves_designed.svg -- \
    --mode designed --trials "$designed" --mismatch paper
run sensitivity_designed.svg -- \
    --mode designed --trials "$sensitivity" --mismatch paper --sensitivity
run "" -- --mode designed --trials "$heldout" --seed 2 --mismatch paper
run "" -- --mode shadow --trials "$shadow" --mismatch paper
mkdir -p "$out"
cp "$tables" "$out/table1_tables.md"
made=("$runs"/charts/*.svg)
[ -e "${made[0]}" ] && cp "${made[@]}" "$out"/
echo "wrote $out/table1_tables.md and the charts into $out"
