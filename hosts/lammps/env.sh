# Sourced by the scripts of hosts/lammps: the paths they share.
# REPO: the repository; TARGET: cargo's target dir; VENV: the LAMMPS wheel's virtual environment;
# LMP: the wheel's LAMMPS executable; MPIRUN: MPICH's mpirun from the mpich wheel; PLUGIN: ours.
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
TARGET="${CARGO_TARGET_DIR:-$REPO/target}"
case "$TARGET" in /*) ;; *) TARGET="$REPO/$TARGET" ;; esac
VENV="${DEMBOND_LAMMPS_VENV:-$TARGET/hosts/lammps-venv}"
PY="$VENV/bin/python"
SITE="$VENV/lib/python3.$("$PY" -c 'import sys; print(sys.version_info[1])' 2>/dev/null || echo 11)/site-packages"
LMP="$SITE/lammps/lmp"
MPIRUN="$VENV/bin/mpirun"
BUILD="$TARGET/hosts/lammps"
PLUGIN="$BUILD/libdembond_lammps.so"
LIBDIR="$TARGET/release"
export LD_LIBRARY_PATH="$VENV/lib:$SITE/lammps:$LIBDIR${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMP_NUM_THREADS=1
export PYTHONDONTWRITEBYTECODE=1
