#!/usr/bin/env bash
# The side-by-side speed comparison (issues 5-6): the same bonded scene, a hexagonal layer of
# 10,000 disks/spheres with 29,601 bonds pulled in tension for 2,000 steps, in four codes, in
# particle-steps per second on one thread (rank) and on two:
#   1. the bundled driver (crates/engine/benches/driver.rs, exponential softening, best of 3);
#   2. YADE 2023.02a CPM (hosts/yade/bench/run.sh);
#   3. LAMMPS 22Jul2025 bpm/spring and bpm/rotational, and
#   4. LAMMPS with the dembond plugin (hosts/lammps/bench/throughput.py; same integrator);
# then inside the hosts in 3D:
#   5. LAMMPS: the plugin against bpm/rotational and bpm/spring on an FCC block of about 8,000
#      spheres (hosts/lammps/bench/throughput_3d.py);
#   6. LIGGGHTS 3.8: cohesion dembond against hooke/history alone on a cubic block of 4,096
#      spheres (hosts/liggghts/bench/throughput.py).
# DEMBOND_BENCH_BASELINE_PLUGIN=PATH adds a row "dembond/base" to 3-5: another build of the LAMMPS
# plugin (e.g. from an older commit) run side by side. --hosts: sections 3-6 only.
# Prints figures; no assertions. The machine is shared: compare figures of one run only, and read
# the load average printed with them. About 3 minutes. With --record, the figures are appended to
# results/speed_history.csv (the one record of speed over time; scripts/speed_record.py).
#   bash scripts/speed.sh [--out DIR] [--record] [--hosts]   # DIR/speed.txt and DIR/report.md as well
set -euo pipefail
invocation="bash scripts/speed.sh${*:+ $*}"
out=""
out_arg=""
record=""
hosts_only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out_arg="${2:?--out needs a folder}"; out="$(realpath -m "$out_arg")"; shift 2 ;;  # relative to where it was called from
    --record) record=1; shift ;;
    --hosts) hosts_only=1; shift ;;
    *) echo "usage: bash scripts/speed.sh [--out DIR] [--record] [--hosts]" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.."
started_utc="$(date -u '+%Y-%m-%d %H:%M')"
record_run() { # FILE: the run's figures appended to results/speed_history.csv
  python3 scripts/speed_record.py --command "$invocation" --date "$started_utc" < "$1"
}

measure() {
echo "# side-by-side speed, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
if [ -z "$hosts_only" ]; then
echo "## 1. bundled driver (cargo bench --bench driver)"
DEMBOND_BENCH_LAYER_ONLY=1 cargo bench --quiet --bench driver 2>/dev/null
echo
echo "## 2. YADE CPM and CohFrict"
bash hosts/yade/install.sh >/dev/null
REPEAT="${REPEAT:-2}" bash hosts/yade/bench/run.sh cpm cohfrict | grep -v '^RESULT'
echo
fi
echo "## 3-4. LAMMPS bpm/spring, bpm/rotational and bond_style dembond"
bash hosts/lammps/install.sh >/dev/null
bash hosts/lammps/build.sh >/dev/null
source hosts/lammps/env.sh
work="${CARGO_TARGET_DIR:-target}/speed-lammps"
mkdir -p "$work"
"$PY" hosts/lammps/bench/throughput.py "$work"
echo
echo "## 5. LAMMPS in 3D: bond_style dembond, bpm/rotational and bpm/spring"
"$PY" hosts/lammps/bench/throughput_3d.py "$work-3d"
echo
echo "## 6. LIGGGHTS: cohesion dembond against hooke/history"
bash hosts/liggghts/install.sh >/dev/null
bash hosts/liggghts/build.sh >/dev/null
python3 hosts/liggghts/bench/throughput.py 16 1000 "${CARGO_TARGET_DIR:-target}/speed-liggghts"
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
}

if [ -z "$out" ]; then
  if [ -n "$record" ]; then
    run_log="$(mktemp)"
    trap 'rm -f "$run_log"' EXIT
    measure | tee "$run_log"
    record_run "$run_log"
  else
    measure
  fi
  exit 0
fi
# --out DIR: also DIR/speed.txt (the output above) and DIR/report.md (a table of it, with the
# machine, the command and the date), which `dembond report --out PARENT` inlines.
mkdir -p "$out"
started="$started_utc UTC"
measure | tee "$out/speed.txt"
{
  echo "# Speed: the side-by-side scene against YADE and LAMMPS"
  echo
  echo "\`$invocation\` started $started, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) logical cores (shared: compare figures of this run only; the load average is in [speed.txt](speed.txt)). A hexagonal layer of 10,000 disks (spheres in YADE) with 29,601 bonds pulled in tension for 2,000 steps to about twice the bonds' crack-onset strain (in every code; a third of the bonds soften); particle-steps per second (M)."
  echo
  awk '
    /from u_e: /      { blk = "ue" }
    /from the force: / { blk = "ff" }
    /^1 thread /                      { if (blk == "ff") e1 = $(NF-1) / 1e6; else d1 = $(NF-1) / 1e6 }
    /^2 threads, parallel bond pass / { if (blk == "ff") e2 = $(NF-1) / 1e6; else d2 = $(NF-1) / 1e6 }
    /^2 threads, default/             { if (blk == "ff") ed = $(NF-1) / 1e6; else dd = $(NF-1) / 1e6 }
    /^cpm +-j1/      { c1 = $3 }   /^cpm +-j2/      { c2 = $3 }
    /^cohfrict +-j1/ { f1 = $3 }   /^cohfrict +-j2/ { f2 = $3 }
    /^hexagonal layer:/ { lmp = "2d" }  /^FCC block:/ { lmp = "3d"; block3 = $3 " spheres, " $5 " bonds" }
    /^dembond +1 / && lmp == "2d"    { l1 = $3 }  /^dembond +2 / && lmp == "2d"    { l2 = $3 }
    /^bpm\/spring +1 / && lmp == "2d" { b1 = $3 } /^bpm\/spring +2 / && lmp == "2d" { b2 = $3 }
    /^bpm\/rotational +1 / && lmp == "2d" { r1 = $3 } /^bpm\/rotational +2 / && lmp == "2d" { r2 = $3 }
    /^dembond +1 / && lmp == "3d"    { m1 = $3 }  /^dembond +2 / && lmp == "3d"    { m2 = $3 }
    /^bpm\/spring +1 / && lmp == "3d" { s1 = $3 } /^bpm\/spring +2 / && lmp == "3d" { s2 = $3 }
    /^bpm\/rotational +1 / && lmp == "3d" { t1 = $3 } /^bpm\/rotational +2 / && lmp == "3d" { t2 = $3 }
    /^gran hooke tangential history cohesion dembond / { gc1 = $(NF-1); gc2 = $NF; next }
    /^gran hooke tangential history /                  { gh1 = $(NF-1); gh2 = $NF }
    END {
      print "| code | 1 thread / rank | 2 threads / ranks |"
      print "| --- | ---: | ---: |"
      if (d1 != "") {    # not with --hosts
        printf "| bundled driver, exponential softening, the paper'"'"'s NR from u_e (2 threads: parallel bond pass / default) | %.2f | %.2f / %.2f |\n", d1, d2, dd
        printf "| bundled driver, exponential softening, NR from the force | %.2f | %.2f / %.2f |\n", e1, e2, ed
        printf "| YADE 2023.02a CPM | %s | %s |\n", c1, c2
        printf "| YADE 2023.02a CohFrict | %s | %s |\n", f1, f2
      }
      printf "| LAMMPS 22Jul2025, bond_style dembond (our plugin) | %s | %s |\n", l1, l2
      printf "| LAMMPS 22Jul2025, bpm/spring | %s | %s |\n", b1, b2
      printf "| LAMMPS 22Jul2025, bpm/rotational | %s | %s |\n", r1, r2
      if (m1 > 0) {
        printf "\nInside the hosts in 3D (M particle-steps/s): LAMMPS, an FCC block of %s pulled gently (bonds elastic), 500 steps; LIGGGHTS, a cubic block of 4,096 spheres, 1,000 steps.\n\n", block3
        print "| code | 1 rank | 2 ranks |"
        print "| --- | ---: | ---: |"
        printf "| LAMMPS, bond_style dembond (our plugin) | %s | %s |\n", m1, m2
        printf "| LAMMPS, bpm/rotational | %s | %s |\n", t1, t2
        printf "| LAMMPS, bpm/spring | %s | %s |\n", s1, s2
        printf "| LIGGGHTS 3.8, gran hooke/history + cohesion dembond (our plugin) | %s | %s |\n", gc1, gc2
        printf "| LIGGGHTS 3.8, gran hooke/history | %s | %s |\n", gh1, gh2
        if (t1 > 0) printf "\nThe LAMMPS plugin in 3D is %.2f times bpm/rotational on 1 rank (issue 34 asks for 3), %.2f on 2.\n", m1 / t1, m2 / t2
        if (b1 > 0) printf "In 2D it is %.2f times bpm/spring on 1 rank, %.2f on 2.\n", l1 / b1, l2 / b2
      }
      if (c1 > 0) printf "\nThe driver on one thread is %.1f times YADE CPM on one thread with the paper'"'"'s start, %.1f times with the start from the force (issue 6 asks for 10).\n", d1 / c1, e1 / c1
    }' "$out/speed.txt"
} > "$out/report.md"
echo "wrote $out/report.md"
if [ -n "$record" ]; then
  record_run "$out/speed.txt"
fi
