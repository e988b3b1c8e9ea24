"""The paper's tension specimen (quick variant) in LAMMPS, from a packing exported by the driver."""
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

from common import PLUGIN, PREAMBLE_2D, fmt, run_lammps, thermo
from model_export import Model


def prepare(model_file, work):
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    m = Model(model_file)
    rmax = m.write_data(work / "tension.data", work / "masses.in")
    return m, rmax


def script(m, rmax, model_file, steps, every=200, balance_at=None, ranks=1):
    s = PREAMBLE_2D.format(cutoff=8 * rmax) + f"""processors * * 1
plugin load {PLUGIN}
read_data tension.data
include masses.in
bond_style dembond
bond_coeff 1 {m.bond_coeff()}
dembond/import {Path(model_file).resolve()}
group free type 1
group left type 2
group right type 3
group grips type 2 3
timestep {fmt(m.dt)}
neighbor {fmt(rmax)} bin
fix cd free dembond/cd damping {fmt(m.damping)}
fix grip grips dembond/cd driven yes
compute fl left reduce sum fx
compute fr right reduce sum fx
compute db all dembond/bonds
variable F equal 0.5*(c_fl-c_fr)
thermo_style custom step v_F c_db[5] c_db[4] c_db[2] c_db[3] f_cd
thermo_modify format float %.17g norm no
thermo {every}
variable Ff format F %.17g
fix everystep all print 1 "${{Ff}}" file force_every_step.txt screen no
"""
    if balance_at:
        # move the cut between the ranks: atoms (and their bond states) change rank mid-run
        cut = "balance 1.0 x 0.3\n" if ranks == 2 else "write_restart half.restart\n"
        s += f"run {balance_at}\n{cut}run {steps - balance_at}\n"
    else:
        s += f"run {steps}\n"
    s += """write_dump all custom final.dump id x y vx vy omegaz modify sort id format float %.17g
"""
    return s


def resume_script(m, rmax, restart, steps):
    """Continue from a restart file (written on another number of ranks) to `steps`."""
    return f"""units si
processors * * 1
plugin load {PLUGIN}
read_restart {Path(restart).resolve()}
comm_modify vel yes cutoff {8 * rmax!r}
neighbor {fmt(rmax)} bin
fix cd free dembond/cd damping {fmt(m.damping)}
fix grip grips dembond/cd driven yes
compute fl left reduce sum fx
compute fr right reduce sum fx
variable F equal 0.5*(c_fl-c_fr)
thermo_style custom step v_F
thermo_modify format float %.17g
thermo 1000
run {steps} upto
write_dump all custom final.dump id x y vx vy omegaz modify sort id format float %.17g
"""


def resume(model_file, restart, work, steps, ranks):
    m, rmax = prepare(model_file, work)
    log, wall = run_lammps(resume_script(m, rmax, restart, steps), work, f"resumed_{ranks}", ranks=ranks)
    return (Path(work) / "final.dump").read_text().split("ITEM: ATOMS")[1]


def run(model_file, work, steps, ranks=1, every=200, balance_at=None, name=None):
    m, rmax = prepare(model_file, work)
    name = name or f"tension_{ranks}"
    log, wall = run_lammps(script(m, rmax, model_file, steps, every, balance_at, ranks), work, name, ranks=ranks)
    rows = {}
    # the peak over every step, as the driver takes it
    text = (Path(work) / "force_every_step.txt").read_text().splitlines()
    peak = max(float(x) for x in text if x and not x.startswith("#"))
    for r in thermo(log):
        rows[int(r["Step"])] = r    # a step printed twice (end of one run, start of the next) is the same
    dump = Path(work) / "final.dump"
    final = dump.read_text().split("ITEM: ATOMS")[1]
    (Path(work) / f"{name}.final.dump").write_text(final)
    return m, rows, wall, log, peak, final


if __name__ == "__main__":
    # python3 tension_lammps.py MODEL OUTDIR STEPS: write tension.data, masses.in and in.tension
    # (run it there with $LMP -in in.tension, or $MPIRUN -n N $LMP -in in.tension)
    model_file, out, steps = sys.argv[1], Path(sys.argv[2]), int(sys.argv[3])
    m, rmax = prepare(model_file, out)
    (out / "in.tension").write_text(script(m, rmax, model_file, steps))
    print(f"wrote {out}/tension.data, masses.in, in.tension ({len(m.p)} particles, {len(m.b)} bonds)")
