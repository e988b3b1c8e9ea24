"""Shared helpers of the LIGGGHTS host checks: paths, writing inputs, running LIGGGHTS with the
plugin preloaded, reading its thermo output."""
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
LIGGGHTS = Path(os.environ.get("DEMBOND_LIGGGHTS") or "/usr/bin/liggghts")
MPIRUN = Path(os.environ.get("DEMBOND_LIGGGHTS_MPIRUN") or "/usr/bin/mpirun.openmpi")
PLUGIN = TARGET / "hosts" / "liggghts" / "libdembond_liggghts.so"
DEMBOND = TARGET / "release" / "dembond"

# The section 3.1 bond of `dembond contact` (its defaults), with g_f raised tenfold: the sphere
# area pi R^2 (R = 5 mm) is 127 times smaller than the 2D area 2 R t with t = 1 m, and with the
# default 25 J/m^2 the softening laws would snap back.
KN, KS, SN, SS, MU, GF = 33e9, 16.5e9, 35e3, 35e3, 0.5, 2500.0


def env():
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    e["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    e["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    e["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
    return e


def require_host():
    """The host must be there: a missing LIGGGHTS, MPI or plugin is a failure, never a skip."""
    missing = [str(p) for p in (LIGGGHTS, MPIRUN, PLUGIN, DEMBOND) if not p.exists()]
    if missing:
        print("missing: " + ", ".join(missing) + " (run hosts/liggghts/check.sh)", file=sys.stderr)
        print("0 passed, 1 failed")
        sys.exit(1)


def run_liggghts(script_text, workdir, name, ranks=1, timeout=600):
    """Run LIGGGHTS with the plugin preloaded on `script_text` in `workdir`; (log path, seconds)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    inp = workdir / f"{name}.in"
    log = workdir / f"{name}.log"
    inp.write_text(script_text)
    cmd = [str(LIGGGHTS), "-in", inp.name, "-log", log.name, "-screen", "none"]
    e = env()
    if ranks > 1:
        cmd = [str(MPIRUN), "-n", str(ranks), "-x", f"LD_PRELOAD={PLUGIN}", "-x", "OMP_NUM_THREADS"] + cmd
    else:
        e["LD_PRELOAD"] = str(PLUGIN)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=workdir, env=e, capture_output=True, text=True, timeout=timeout)
    wall = time.time() - t0
    text = log.read_text(errors="replace") if log.exists() else ""
    if p.returncode != 0 or "ERROR" in text:
        raise RuntimeError(f"LIGGGHTS failed ({name}, rc {p.returncode}):\n{p.stdout[-2000:]}{p.stderr[-2000:]}\n{text[-3000:]}")
    return log, wall


def thermo(log):
    """All thermo rows of a LIGGGHTS log as a list of dicts (column name -> float)."""
    rows, cols = [], None
    for line in Path(log).read_text(errors="replace").splitlines():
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


def fmt(x):
    """A float as LIGGGHTS reads it back to the same double."""
    return repr(float(x))


def preamble(box, skin, ntypes=1, law="exponential_softening", settings="", cohesion=True,
             models="model hooke tangential history"):
    """The common head of every input: SI units, granular spheres, the host's contact model
    (`models`, Hooke with tangential history by default) and the dembond cohesion model with its fix property/global
    entries (the same bond for every type pair)."""
    lo, hi = box
    n = ntypes * ntypes

    def pair(v):
        return " ".join([fmt(v)] * n)

    return f"""units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
processors * 1 1
region box block {fmt(lo[0])} {fmt(hi[0])} {fmt(lo[1])} {fmt(hi[1])} {fmt(lo[2])} {fmt(hi[2])} units box
create_box {ntypes} box
neighbor {fmt(skin)} bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {" ".join(["1e9"] * ntypes)}
fix m2 all property/global poissonsRatio peratomtype {" ".join(["0.3"] * ntypes)}
fix m3 all property/global coefficientRestitution peratomtypepair {ntypes} {pair(0.5)}
fix m4 all property/global coefficientFriction peratomtypepair {ntypes} {pair(0.5)}
fix m5 all property/global characteristicVelocity scalar 1.0
fix b1 all property/global dembondKn peratomtypepair {ntypes} {pair(KN)}
fix b2 all property/global dembondKs peratomtypepair {ntypes} {pair(KS)}
fix b3 all property/global dembondTensileStrength peratomtypepair {ntypes} {pair(SN)}
fix b4 all property/global dembondShearStrength peratomtypepair {ntypes} {pair(SS)}
fix b5 all property/global dembondFriction peratomtypepair {ntypes} {pair(MU)}
fix b6 all property/global dembondFractureEnergy peratomtypepair {ntypes} {pair(GF)}
variable dembond_law string {law}
pair_style gran {models} {"cohesion dembond " + settings if cohesion else ""}
pair_coeff * *
"""
