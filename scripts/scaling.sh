#!/usr/bin/env bash
# Scaling study of docs/performance.md: converter-thesis (settling bath,
# thesis parameters) rescaled to 50 k, 200 k, 800 k and 3 M fluid particles,
# on 1 and 2 threads. Appends one row per run to the CSV given (default
# scaling.csv). Takes about 10 minutes on 2 cores.
set -euo pipefail
out=${1:-scaling.csv}
cargo build --release --quiet
for spec in 50000:20 200000:10 800000:4 3000000:2; do
  n=${spec%:*}
  steps=${spec#*:}
  for threads in 1 2; do
    ./target/release/sphdem bench converter-thesis --particles "$n" --steps "$steps" \
      --threads "$threads" --csv "$out"
  done
done
