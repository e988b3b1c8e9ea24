#!/usr/bin/env bash
# Build libdembond.so (if missing) and the LAMMPS plugin libdembond_lammps.so against the wheel's
# headers and MPICH's mpi.h (OpenMPI's header changes the layout of the LAMMPS classes).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
[ -x "$LMP" ] || { echo "build.sh: no LAMMPS at $LMP (run hosts/lammps/install.sh)" >&2; exit 1; }
# Always ask cargo (a no-op when up to date): a stale libdembond.so would fail the ABI check.
(cd "$REPO" && CARGO_TARGET_DIR="$TARGET" cargo build --release --lib --quiet)
command -v "${CXX:-g++}" >/dev/null || { echo "build.sh: no C++ compiler ${CXX:-g++} (apt-get install g++)" >&2; exit 1; }
INC="$SITE/lammps/include/lammps"
[ -f "$INC/bond.h" ] || { echo "build.sh: LAMMPS headers missing in $INC" >&2; exit 1; }
[ -f "$VENV/include/mpi.h" ] || { echo "build.sh: MPICH mpi.h missing in $VENV/include" >&2; exit 1; }
mkdir -p "$BUILD"
SRC="$HERE/src"
STAMP="$BUILD/.plugin.stamp"
NEWEST=$(ls -t "$SRC"/*.cpp "$SRC"/*.h "$REPO/include/dembond.h" "$LIBDIR/libdembond.so" | head -1)
if [ -f "$PLUGIN" ] && [ "$PLUGIN" -nt "$NEWEST" ]; then
  echo "plugin up to date: $PLUGIN"
  exit 0
fi
# -fno-math-errno: sqrt without the errno branch; -fopenmp-simd: the `omp simd` loops of the
# bond kinematics vectorised (no OpenMP runtime). Neither changes a result.
${CXX:-g++} -std=c++17 -O2 -g -fPIC -shared -DLAMMPS_SMALLBIG -ffp-contract=off -fno-math-errno -fopenmp-simd \
  -Wall -Wextra -Wno-unused-parameter \
  -I"$INC" -I"$VENV/include" -I"$REPO/include" \
  "$SRC"/*.cpp -o "$PLUGIN.tmp" \
  -L"$LIBDIR" -ldembond -Wl,-rpath,"$LIBDIR"
mv "$PLUGIN.tmp" "$PLUGIN"
touch "$STAMP"
echo "built $PLUGIN"
