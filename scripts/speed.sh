#!/usr/bin/env bash
# The side-by-side speed comparison (issues 5-6): the same bonded scene, a hexagonal layer of
# 10,000 disks/spheres with 29,601 bonds pulled in tension for 2,000 steps, in four codes, in
# particle-steps per second on one thread (rank) and on two:
#   1. the bundled driver (benches/driver.rs, exponential softening, best of 3);
#   2. YADE 2023.02a CPM (hosts/yade/bench/run.sh);
#   3. LAMMPS 22Jul2025 bpm/spring and
#   4. LAMMPS with the dembond plugin (hosts/lammps/bench/throughput.py; same integrator).
# Prints figures; no assertions. The machine is shared: compare figures of one run only, and read
# the load average printed with them. About 3 minutes.
#   bash scripts/speed.sh
set -euo pipefail
cd "$(dirname "$0")/.."
echo "# side-by-side speed, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "## 1. bundled driver (cargo bench --bench driver)"
DEMBOND_BENCH_LAYER_ONLY=1 cargo bench --quiet --bench driver 2>/dev/null
echo
echo "## 2. YADE CPM and CohFrict"
bash hosts/yade/install.sh >/dev/null
REPEAT="${REPEAT:-2}" bash hosts/yade/bench/run.sh cpm cohfrict | grep -v '^RESULT'
echo
echo "## 3-4. LAMMPS bpm/spring and bond_style dembond"
bash hosts/lammps/install.sh >/dev/null
bash hosts/lammps/build.sh >/dev/null
source hosts/lammps/env.sh
work="${CARGO_TARGET_DIR:-target}/speed-lammps"
mkdir -p "$work"
"$PY" hosts/lammps/bench/throughput.py "$work"
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
