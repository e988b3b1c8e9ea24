#!/usr/bin/env bash
# One tension run of the 3D specimen in LAMMPS or LIGGGHTS, from the input writers to the CSV.
#
#   bash hosts/specimen3d/run_hosts.sh lammps|liggghts DAMPING OUT.csv [SPECIMEN.txt [RANKS]]
#
# DAMPING: lammps local|viscous, liggghts viscous|none (lammps_input.py, liggghts_input.py).
# Work files in ${CARGO_TARGET_DIR:-target}/specimen3d/<name of OUT.csv>/; the wall time of the
# host run alone is printed and written to OUT.csv's folder as <name>.wall. Runs under nice -n 5.
# Needs the plugins built (hosts/lammps/build.sh, hosts/liggghts/build.sh) and, for LAMMPS,
# DEMBOND_LAMMPS_VENV where the wheel is not in the default place (hosts/lammps/env.sh).
set -euo pipefail
HOST="$1"; DAMP="$2"; OUT="$(realpath -m "$3")"
SP3D="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SPEC="$(realpath "${4:-$SP3D/specimen.txt}")"
RANKS="${5:-1}"
source "$SP3D/../$HOST/env.sh"
NAME="$(basename "$OUT" .csv)"
WORK="$TARGET/specimen3d/$NAME"
rm -rf "$WORK"
python3 "$SP3D/${HOST}_input.py" "$WORK" --specimen "$SPEC" --damping "$DAMP"
cd "$WORK"
t0=$(date +%s.%N)
if [ "$HOST" = lammps ]; then
  if [ "$RANKS" -gt 1 ]; then
    nice -n 5 "$MPIRUN" -n "$RANKS" "$LMP" -var PLUGIN "$PLUGIN" -in in.tension3d -log log.lammps -screen none
  else
    nice -n 5 "$LMP" -var PLUGIN "$PLUGIN" -in in.tension3d -log log.lammps -screen none
  fi
else
  if [ "$RANKS" -gt 1 ]; then
    nice -n 5 "$MPIRUN" -n "$RANKS" -x LD_PRELOAD="$PLUGIN" "$LIGGGHTS" -in in.tension3d -log log.liggghts -screen none
  else
    LD_PRELOAD="$PLUGIN" nice -n 5 "$LIGGGHTS" -in in.tension3d -log log.liggghts -screen none
  fi
fi
t1=$(date +%s.%N)
WALL=$(python3 -c "print('%.0f' % ($t1 - $t0))")
grep -h "Loop time" log.* || true
mkdir -p "$(dirname "$OUT")"
python3 "$SP3D/${HOST}_input.py" --csv "$WORK" "$OUT" --specimen "$SPEC" --damping "$DAMP"
echo "$HOST $DAMP $(basename "$SPEC") $RANKS rank(s): wall $WALL s" | tee "${OUT%.csv}.wall"
