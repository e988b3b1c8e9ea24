"""Shared helpers of the LAMMPS host checks: paths, running LAMMPS, reading its thermo output."""
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
HOST = HERE.parent
REPO = HOST.parent.parent
TARGET = Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target")
if not TARGET.is_absolute():
    TARGET = REPO / TARGET
VENV = Path(os.environ.get("DEMBOND_LAMMPS_VENV") or TARGET / "hosts" / "lammps-venv")
SITE = next((VENV / "lib").glob("python3.*/site-packages"), VENV / "lib" / "site-packages")
LMP = SITE / "lammps" / "lmp"
MPIRUN = VENV / "bin" / "mpirun"
BUILD = TARGET / "hosts" / "lammps"
PLUGIN = BUILD / "libdembond_lammps.so"
LIBDIR = TARGET / "release"
DEMBOND = LIBDIR / "dembond"


def env():
    e = dict(os.environ)
    e["LD_LIBRARY_PATH"] = ":".join(
        [str(VENV / "lib"), str(SITE / "lammps"), str(LIBDIR)]
        + ([e["LD_LIBRARY_PATH"]] if e.get("LD_LIBRARY_PATH") else []))
    e["OMP_NUM_THREADS"] = "1"
    return e


def require_host():
    """The host must be there: a missing LAMMPS, MPI or plugin is a failure, never a skip."""
    missing = [str(p) for p in (LMP, MPIRUN, PLUGIN, DEMBOND) if not p.exists()]
    if missing:
        print("missing: " + ", ".join(missing) + " (run hosts/lammps/check.sh)", file=sys.stderr)
        print("0 passed, 1 failed")
        sys.exit(1)


def run_lammps(script_text, workdir, name, ranks=1, timeout=600):
    """Run LAMMPS on `script_text` in `workdir`; return (log path, wall seconds)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    inp = workdir / f"{name}.in"
    log = workdir / f"{name}.log"
    inp.write_text(script_text)
    cmd = [str(LMP), "-in", inp.name, "-log", log.name, "-screen", "none"]
    if ranks > 1:
        cmd = [str(MPIRUN), "-n", str(ranks)] + cmd
    t0 = time.time()
    p = subprocess.run(cmd, cwd=workdir, env=env(), capture_output=True, text=True, timeout=timeout)
    wall = time.time() - t0
    if p.returncode != 0:
        tail = log.read_text()[-3000:] if log.exists() else ""
        raise RuntimeError(f"LAMMPS failed ({name}, rc {p.returncode}):\n{p.stdout[-2000:]}{p.stderr[-2000:]}\n{tail}")
    return log, wall


def thermo(log):
    """All thermo rows of a LAMMPS log as a list of dicts (column name -> float)."""
    rows, cols = [], None
    for line in Path(log).read_text().splitlines():
        s = line.split()
        if s and s[0] == "Step":
            cols = s
            continue
        if cols is None:
            continue
        if line.startswith("Loop time"):
            cols = None
            continue
        if len(s) == len(cols):
            try:
                rows.append(dict(zip(cols, map(float, s))))
            except ValueError:
                pass
    return rows


class Tally:
    """Counts assertions and prints the closing 'N passed, M failed' line."""

    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return ok

    def finish(self):
        print(f"{self.passed} passed, {self.failed} failed")
        sys.exit(1 if self.failed else 0)


PREAMBLE_2D = """units si
dimension 2
boundary f f p
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {cutoff!r}
special_bonds lj 0 1 1 coul 1 1 1
"""


# The disks of two_particle_data() weigh as 2D disks of density 2400 kg/m^3 per metre of thickness
# (rho pi R^2): the data file's density column gives a sphere's mass, which bond dembond refuses.
DISC_MASS = "set group all density/disc 2400.0\n"


def fmt(x):
    """A float as LAMMPS reads it back to the same double."""
    return repr(float(x))


def two_particle_data(radius):
    """A LAMMPS data file (atom style bpm/sphere) of two touching disks of radius `radius` (m) on
    the x axis, bonded by bond type 1: the two-particle pulls of check_pull.py and check_bpm.py."""
    return f"""two-particle pull

2 atoms
1 bonds
1 atom types
1 bond types

-0.05 0.05 xlo xhi
-0.05 0.05 ylo yhi
-0.5 0.5 zlo zhi

Atoms # bpm/sphere

1 1 1 {fmt(2 * radius)} 2400 {fmt(-radius)} 0 0
2 1 1 {fmt(2 * radius)} 2400 {fmt(radius)} 0 0

Bonds

1 1 1 2
"""
