#!/usr/bin/env bash
# Compares benchmark binaries on a shared, noisy machine: runs them in alternation, ROUNDS times,
# each with 3 repetitions, and prints per binary and benchmark the fastest of the rounds' medians
# (the least disturbed), then the range of the rounds' medians. Figures are then read as ratios
# within one binary's line set.
#   scripts/bench-ab.sh FILTER ROUNDS BINARY...
# e.g. scripts/bench-ab.sh 'MillionLights|CatII' 8 /tmp/before build/release/bench/caligo_scheduler_bench
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 FILTER ROUNDS BINARY..." >&2
  exit 2
fi
filter=$1 rounds=$2
shift 2
for _ in $(seq "$rounds"); do
  for b in "$@"; do
    "$b" --benchmark_min_time=0.2 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
      --benchmark_filter="$filter" 2>/dev/null |
      awk -v b="$b" '/_median/ {print b, $1, $2, $3}'
  done
done | awk '{k = $1 " " $2; if (!(k in m) || $3 < m[k]) {m[k] = $3; u[k] = $4}
             if (!(k in hi) || $3 > hi[k]) hi[k] = $3}
            END {for (k in m) print k, m[k], u[k], "(rounds " m[k] "-" hi[k] ")"}' | sort -k2,2 -k1,1
