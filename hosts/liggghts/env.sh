# Sourced by the scripts of hosts/liggghts: the paths they share.
# REPO: the repository; TARGET: cargo's target dir; LIGGGHTS: Debian's executable; MPIRUN: the
# OpenMPI mpirun it is built with; SRCDIR: LIGGGHTS' source (apt-get source) with the generated
# style_*.h headers; PLUGIN: ours (loaded with LD_PRELOAD, see README.md); DEMBOND: the CLI.
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
TARGET="${CARGO_TARGET_DIR:-$REPO/target}"
case "$TARGET" in /*) ;; *) TARGET="$REPO/$TARGET" ;; esac
LIGGGHTS="${DEMBOND_LIGGGHTS:-/usr/bin/liggghts}"
MPIRUN="${DEMBOND_LIGGGHTS_MPIRUN:-/usr/bin/mpirun.openmpi}"
SRCDIR="$TARGET/hosts/liggghts-src"
STYLEDIR="$SRCDIR/style"
BUILD="$TARGET/hosts/liggghts"
PLUGIN="$BUILD/libdembond_liggghts.so"
LIBDIR="$TARGET/release"
DEMBOND="$LIBDIR/dembond"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1   # CI containers run as root
export OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
export PYTHONDONTWRITEBYTECODE=1
