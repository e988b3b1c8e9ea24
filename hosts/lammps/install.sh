#!/usr/bin/env bash
# Install LAMMPS 22Jul2025 (PyPI wheel, with PLUGIN and BPM) and MPICH into a virtual environment
# under the cargo target dir. Idempotent: does nothing when both are there.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
WANT=2025.7.22.4.0
if [ -x "$PY" ] && [ -x "$MPIRUN" ] && "$PY" -c "import importlib.metadata as m, sys; sys.exit(m.version('lammps') != '$WANT')" 2>/dev/null; then
  echo "lammps $WANT and mpich already in $VENV"
  exit 0
fi
mkdir -p "$(dirname "$VENV")"
PYTHON="${PYTHON:-python3}"
if ! "$PYTHON" -m venv --help >/dev/null 2>&1 || ! "$PYTHON" -c "import ensurepip" >/dev/null 2>&1; then
  # Debian's python3 needs python3-venv for `-m venv`
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    apt-get update -qq && apt-get install -y -qq python3-venv
  else
    echo "install.sh: $PYTHON cannot make a venv (install python3-venv)" >&2
    exit 1
  fi
fi
rm -rf "$VENV"
"$PYTHON" -m venv "$VENV"
"$VENV/bin/pip" install --quiet --disable-pip-version-check "lammps==$WANT" mpich
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
[ -x "$LMP" ] || { echo "install.sh: $LMP missing after install" >&2; exit 1; }
[ -x "$MPIRUN" ] || { echo "install.sh: $MPIRUN missing after install" >&2; exit 1; }
echo "installed lammps $WANT and mpich in $VENV"
