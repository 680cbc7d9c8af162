#!/usr/bin/env bash
# sphdem over two network namespaces (Open MPI over TCP between a veth pair, no shared memory),
# against the same on shared memory and one process; each output compared byte for byte
# (the VTU snapshots over ranks are pieces: the CSV ones and diagnostics.csv are compared).
# Usage (root, iproute2, after cargo build --release --features mpi):
#   bash scripts/mpi-netns/setup.sh && bash scripts/mpi-netns/run.sh 1000
# Ranks bound to cores by each "host" would share core 0: --bind-to none.
set -e
B=${B:-$(cd "$(dirname "$0")/../.." && pwd)/target/release/sphdem}
steps=${1:-1000}
here=$(cd "$(dirname "$0")" && pwd)
work=${TMPDIR:-/tmp}/sphdem-mpi-netns
mkdir -p "$work"; cd "$work"
[ -f dam-break.toml ] || $B init dam-break . > /dev/null
common=(run dam-break.toml --threads 1 --max-steps "$steps" --no-preview --force)
rm -rf one tcp shm one2
$B "${common[@]}" --out one 2>&1 | grep done
ip netns exec sphdem-a mpirun --allow-run-as-root -np 2 --bind-to none \
  --host 10.77.0.1:1,10.77.0.2:1 --mca plm_rsh_agent "$here/netns-rsh" \
  --mca btl tcp,self --mca pml ob1 \
  --mca btl_tcp_if_include 10.77.0.0/24 --mca oob_tcp_if_include 10.77.0.0/24 \
  $B "${common[@]}" --out tcp 2>&1 | grep -E "done|over"
mpirun --allow-run-as-root -np 2 $B "${common[@]}" --out shm 2>&1 | grep -E "done|over"
$B run dam-break.toml --threads 2 --max-steps "$steps" --no-preview --force --out one2 2>&1 | grep done
for d in tcp shm one2; do diff -r -x 'checkpoint*' -x vtu one $d > /dev/null && echo "$d: byte-identical to one process" || echo "$d: DIFFERS"; done
