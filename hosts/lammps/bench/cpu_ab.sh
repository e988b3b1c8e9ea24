#!/usr/bin/env bash
# CPU time of LAMMPS runs, interleaved over two rounds: the inputs NAME.in that a bench left in
# DIR (throughput.py, throughput_3d.py), each run under `perf stat -e task-clock`. On a shared,
# loaded machine the CPU time a run got is steadier than its wall time (the loop time printed
# beside it). Prints one line per run; no assertions.
#   bash hosts/lammps/bench/cpu_ab.sh DIR NAME...   # e.g. target/speed-lammps dembond_1 dembond_base_1 bpm_spring_1
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
cd "$1"
shift
for rep in 1 2; do
  for n in "$@"; do
    t=$(perf stat -x, -e task-clock "$LMP" -in "$n.in" -log "ab_$n.log" -screen none 2>&1 >/dev/null | cut -d, -f1)
    echo "$n rep$rep cpu_ms=$t $(grep -o 'Loop time of [0-9.]*' "ab_$n.log") load=$(cut -d' ' -f1 /proc/loadavg)"
  done
done
