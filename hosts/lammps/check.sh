#!/usr/bin/env bash
# The LAMMPS host's checks: install the wheel (idempotent), build libdembond, the dembond binary and
# the plugin, then run the two-particle pulls, the tension specimen on 1 and 2 ranks, the BPM
# comparison, the create_bonds / break yes / 1-vs-2-ranks usage check, the state check
# (minimize refused, write_data / dembond/read_data, 2D masses, inversions, compute, restart)
# and the 3D and kinematics check. Exits non-zero on any failure; a missing host is a
# failure, never a skip.
# Closing line: "N passed, M failed" (the sum over the checks).
set -uo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$HERE/env.sh"
WORK="${DEMBOND_LAMMPS_WORK:-$TARGET/hosts/lammps-checks}"
fail_setup() { echo "check.sh: $1" >&2; echo "0 passed, 1 failed"; exit 1; }

bash "$HERE/install.sh" || fail_setup "installing LAMMPS and MPICH failed"
source "$HERE/env.sh"
(cd "$REPO" && CARGO_TARGET_DIR="$TARGET" cargo build --release --quiet) || fail_setup "cargo build --release failed"
bash "$HERE/build.sh" || fail_setup "building the plugin failed"

passed=0; failed=0
for check in check_pull check_tension check_bpm check_usage check_state check_3d; do
  echo "== $check"
  out="$WORK/$check.out"
  mkdir -p "$WORK"
  start=$(date +%s)
  "$PY" "$HERE/checks/$check.py" "$WORK/$check" 2>&1 | tee "$out"
  rc=${PIPESTATUS[0]}
  line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$out" | tail -1)
  p=$(echo "$line" | awk '{print $1}'); f=$(echo "$line" | awk '{print $3}')
  if [ -z "$line" ]; then p=0; f=1; fi
  if [ "$rc" -ne 0 ] && [ "${f:-0}" -eq 0 ]; then f=1; fi
  passed=$((passed + p)); failed=$((failed + f))
  echo "== $check: $(( $(date +%s) - start )) s"
done
echo "lammps host: $passed passed, $failed failed"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
