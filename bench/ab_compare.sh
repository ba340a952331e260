#!/bin/bash
# Side-by-side speed of two builds of bench_simulate (the VM's speed drifts by several per cent
# over a day, so a before/after figure is only meaningful with the two binaries alternating):
#   bench/ab_compare.sh OLD/bench_simulate NEW/bench_simulate ['Table1_(RK4|Adaptive)$']
# Runs the two alternately, three rounds of three repetitions each, and prints for every
# benchmark the smallest of its medians (µs or ms as Google Benchmark reports them).
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 OLD_BENCH NEW_BENCH [FILTER]" >&2
  exit 2
fi
old=$1 new=$2 filter=${3:-'Table1_(RK4|Adaptive)$'}
printf "%-30s %11s %11s %7s\n" benchmark old new change
rows=$(for round in 1 2 3; do
  for tag in old new; do
    bin=$old
    [ "$tag" = new ] && bin=$new
    "$bin" --benchmark_filter="$filter" --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true 2>/dev/null |
      awk -v t="$tag" '$1 ~ /_median$/ {sub(/_median$/, "", $1); print $1, t, $2, $3}'
  done
done | awk '{k = $1 " " $2; if (!(k in m) || $3 < m[k]) {m[k] = $3; u[k] = $4}}
  END {for (k in m) print k, m[k], u[k]}' | sort | awk '
  {if ($2 == "old") o[$1] = $3; else n[$1] = $3; unit[$1] = $4}
  END {for (b in unit) printf "%-30s %8g %-2s %8g %-2s %+6.1f%%\n", b, o[b], unit[b], n[b], unit[b],
                              100 * (n[b] - o[b]) / o[b]}' | sort)
echo "$rows"
