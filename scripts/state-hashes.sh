#!/usr/bin/env bash
# Hashes of the snapshot files (every VTU and CSV a run writes, walls and
# .pvd series included) after a fixed number of steps of every built-in
# example, under both schemes, and of every case of the quick validation
# set (`sphdem validate --quick --export`), each with 1 and 2 threads.
#
# A change that must keep every result bit for bit (a refactor) prints the
# same lines before and after:
#   scripts/state-hashes.sh > before.txt; ...; scripts/state-hashes.sh > after.txt
#   diff before.txt after.txt
# Each line: case, steps, the run's exit code and the hash with 1 thread,
# then "same" when 2 threads gave the same files (or the 2-thread figures).
# About 6 minutes on 2 cores after the build.
#
# Usage: scripts/state-hashes.sh [SPHDEM_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ge 1 ]; then
  bin=$(realpath "$1")
else
  cargo build --release --quiet
  bin=$PWD/target/release/sphdem
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One run: exit code and a hash over the files of vtu/ and csv/.
run_hash() {
  local case=$1 steps=$2 threads=$3 out
  shift 3
  out=$work/out-$threads
  rm -rf "$out"
  local rc=0
  "$bin" run "$case" --out "$out" --threads "$threads" --quiet --no-preview \
    --max-steps "$steps" --set output.checkpoint_interval=off "$@" \
    >/dev/null 2>&1 || rc=$?
  local hash
  hash=$(cd "$out" && find vtu csv -type f 2>/dev/null | LC_ALL=C sort | xargs -r sha256sum | sha256sum | cut -c1-16)
  echo "rc=$rc $hash"
}

line() {
  local name=$1 case=$2 steps=$3
  shift 3
  local one two
  one=$(run_hash "$case" "$steps" 1 "$@")
  two=$(run_hash "$case" "$steps" 2 "$@")
  if [ "$one" = "$two" ]; then two=same; else two="2 threads: $two"; fi
  printf '%-44s %4s steps  %s  %s\n' "$name" "$steps" "$one" "$two"
}

mkdir -p "$work/examples" "$work/validate"
for example in $("$bin" init --list | awk '{print $1}'); do
  "$bin" init "$example" "$work/examples" >/dev/null
  # "seed" is the thesis scheme's older name, which case files may still use.
  for scheme in seed wcsph; do
    line "$example (${scheme/seed/thesis})" "$work/examples/$example.toml" 40 \
      --set "simulation.scheme=\"$scheme\""
  done
done

"$bin" validate --quick --export "$work/validate" >/dev/null
for case in "$work"/validate/*.toml; do
  line "$(basename "$case" .toml)" "$case" 60
done
