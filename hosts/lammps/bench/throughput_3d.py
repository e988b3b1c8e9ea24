"""Throughput in 3D: bond_style dembond against LAMMPS' bpm/rotational (the BPM bond closest to
ours) and, as a floor, bpm/spring, on one scene: an FCC block of spheres (R = 1 mm, nearest
neighbours touching) bonded at every contact by create_bonds, the outer lattice cell at each end
of x pulled apart at 0.01 m/s for 500 steps, on 1 and 2 MPI ranks. All use the same integrator
(fix dembond/cd, local damping 0.7), so the difference is the bond style. Prints particle-steps
per second from LAMMPS' loop time, and the share of the Bond section.

The pull is gentle: the mean strain reaches about 0.4 of the bonds' crack-onset strain
S_n / (K_n 2R), so the bonds stay elastic and every bond is computed at every step in each style.
dembond: exponential softening, K_n = 50 MN/m, K_s = 25 MN/m, sigma_t = sigma_s = 2 MPa over
A = pi R^2, g_f = 50 N/m (the 3D block of checks/check_3d.py). bpm/spring: k = K_n,
e_crit = S_n / (K_n 2R), gamma = 0, smooth no. bpm/rotational: K_r = K_n, K_s, K_t = K_b = K_s R^2,
critical forces S_n = S_s = sigma pi R^2, critical torques that never bind, no damping.
fix dembond/cd does not integrate orientations, which bpm/rotational reads for its twisting and
bending, so its row is a throughput figure, not a physical run.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import math
import os
import re
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "checks"))
from common import PLUGIN, fmt, require_host, run_lammps  # noqa: E402

R, RHO, KN, KS, SIG, GF = 1e-3, 2400.0, 5e7, 2.5e7, 2e6, 50.0
CELLS = (13, 12, 12)    # FCC lattice cells along x, y, z
STEPS = 500
V_PULL = 0.01

PREAMBLE = """units si
dimension 3
boundary f f f
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {cutoff!r}
"""


def block_data(work):
    """The FCC block bonded on one rank, written to a data file (create_bonds orders each atom's
    bonds by the neighbour list, which depends on the decomposition). Types: 1 free, 2 and 3 the
    grips (the first and last lattice cell in x). Returns the atoms' and bonds' counts."""
    a = 2 * math.sqrt(2) * R    # FCC: nearest neighbours at 2R
    nx, ny, nz = CELLS
    s = PREAMBLE.format(cutoff=6 * R) + f"""lattice fcc {fmt(a)}
region box block -1 {nx + 1} -1 {ny + 1} -1 {nz + 1}
create_box 3 box bond/types 1 extra/bond/per/atom 12 extra/special/per/atom 60
region blk block 0 {nx} 0 {ny} 0 {nz}
create_atoms 1 region blk
set type 1 diameter {fmt(2 * R)}
set type 1 density {fmt(RHO)}
region lg block INF {fmt(0.9 * a)} INF INF INF INF units box
region rg block {fmt((nx - 0.9) * a)} INF INF INF INF INF units box
set region lg type 2
set region rg type 3
pair_style zero {fmt(3 * R)}
pair_coeff * *
bond_style zero
bond_coeff *
special_bonds lj 0 1 1 coul 0 1 1
create_bonds many all all 1 0.0 {fmt(2.0001 * R)}
write_data block.data nocoeff
"""
    log, _ = run_lammps(s, work, "block_data")
    text = (Path(work) / "block.data").read_text()
    n = int(re.search(r"^(\d+) atoms", text, re.M).group(1))
    nb = int(re.search(r"^(\d+) bonds", text, re.M).group(1))
    return n, nb


def bond_lines(style):
    area = math.pi * R * R
    s_n = SIG * area
    if style == "dembond":
        return ("bond_style dembond\nbond_coeff 1 exponential_softening "
                f"kn {KN!r} ks {KS!r} tensile {SIG!r} shear {SIG!r} friction 0.5 gf {GF!r} "
                "strength stress\n")
    if style == "bpm/spring":
        return f"bond_style bpm/spring smooth no\nbond_coeff 1 {KN!r} {s_n / (KN * 2 * R)!r} 0.0\n"
    # Kr Ks Kt Kb Fcr Fcs Tct Tcb gamma_r gamma_s gamma_t gamma_b (see the module's text)
    t_c = 1e6 * s_n * R
    coeffs = [KN, KS, KS * R * R, KS * R * R, s_n, s_n, t_c, t_c, 0.0, 0.0, 0.0, 0.0]
    return "bond_style bpm/rotational\nbond_coeff 1 " + " ".join(repr(c) for c in coeffs) + "\n"


def script(style, plugin=PLUGIN):
    m = RHO * 4.0 / 3.0 * math.pi * R ** 3
    dt = 0.8 * math.sqrt(m / (12 * (KN + KS)))
    return PREAMBLE.format(cutoff=6 * R) + f"""special_bonds lj 0 1 1 coul 1 1 1
plugin load {plugin}
read_data block.data
pair_style zero {fmt(3 * R)}
pair_coeff * *
{bond_lines(style)}group free type 1
group left type 2
group right type 3
group grips type 2 3
velocity left set {-V_PULL!r} 0 0
velocity right set {V_PULL!r} 0 0
timestep {fmt(dt)}
neighbor {fmt(R)} bin
fix cd free dembond/cd damping 0.7
fix grip grips dembond/cd driven yes
{BOND_COUNTS if style == "dembond" else ""}thermo {STEPS}
run {STEPS}
"""


# dembond's bond counts at the thermo steps (compute dembond/bonds): with a state, broken, softened
BOND_COUNTS = "compute db all dembond/bonds\nthermo_style custom step c_db[1] c_db[2] c_db[3]\n"


def bond_counts(log):
    """The last thermo line's counts of bonds with a state, broken and softened."""
    rows = re.findall(r"^\s*%d\s+(\d+)\s+(\d+)\s+(\d+)\s*$" % STEPS, Path(log).read_text(), re.M)
    return tuple(int(v) for v in rows[-1]) if rows else None


def parse(log):
    text = Path(log).read_text()
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    bond = re.search(r"^Bond\s+\|\s*\S+\s*\|\s*(\S+)", text, re.M)
    t, n_atoms = float(loop.group(1)), int(loop.group(4))
    return n_atoms * STEPS / t, (float(bond.group(1)) / t if bond else float("nan")), t


def main():
    require_host()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-bench-3d")
    work.mkdir(parents=True, exist_ok=True)
    n, nb = block_data(work)
    print(f"FCC block: {n} spheres, {nb} bonds, {STEPS} steps")
    print(f"{'bond style':<14}{'ranks':>6}{'M particle-steps/s':>20}{'Bond share':>12}{'loop s':>9}")
    rates = {}
    # DEMBOND_BENCH_BASELINE_PLUGIN: another build of the plugin (e.g. from an older commit),
    # run as the row "dembond/base" in the same run for a side-by-side comparison
    base = os.environ.get("DEMBOND_BENCH_BASELINE_PLUGIN")
    runs = [("dembond", "dembond", PLUGIN)] + ([("dembond/base", "dembond", base)] if base else [])
    runs += [(style, style, PLUGIN) for style in ("bpm/spring", "bpm/rotational")]
    for label, style, plugin in runs:
        for ranks in (1, 2):
            log, _ = run_lammps(script(style, plugin), work, f"{label.replace('/', '_')}_{ranks}", ranks=ranks)
            rate, share, t = parse(log)
            rates[label, ranks] = rate
            print(f"{label:<14}{ranks:>6}{rate / 1e6:>20.2f}{share:>12.0%}{t:>9.2f}", flush=True)
            if label == "dembond" and ranks == 1:
                counts = bond_counts(log)
    if counts:
        print(f"dembond after {STEPS} steps: {counts[0]} bonds with a state, {counts[1]} broken, "
              f"{counts[2]} softened")
    for ranks in (1, 2):
        print(f"dembond / bpm/rotational on {ranks} rank{'s' if ranks > 1 else ''}: "
              f"{rates['dembond', ranks] / rates['bpm/rotational', ranks]:.2f}x; "
              f"/ bpm/spring: {rates['dembond', ranks] / rates['bpm/spring', ranks]:.2f}x"
              + (f"; /base: {rates['dembond', ranks] / rates['dembond/base', ranks]:.2f}x" if base else ""))


if __name__ == "__main__":
    main()
