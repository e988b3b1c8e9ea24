"""Check 4: the plugin as a user builds a model in LAMMPS itself.

A. Bonds made by LAMMPS: a hexagonal layer (30 x 20 disks) read without bonds, bonded with
   `bond_style zero` + `create_bonds many` (pitfalls: create_bonds needs a bond style and 1-2
   special weights 0 for lj and coul while it runs), then
   switched to `bond_style dembond break yes` (contact bond, strengths as stresses). The states
   are created at the first run from the atoms' radii and the current gaps. Pulled apart until
   bonds break: broken bonds leave `compute count/type bond` (type 0, as LAMMPS BPM does) and their
   fracture energy stays in `compute dembond/bonds`.
B. The same layer with its bonds in the data file, `break yes`, loaded from the uniform-stretch
   velocity field, on 1 and 2 ranks; on 2 ranks the cut is moved half way to just beside an atom
   that then crosses it during the run (re-neighbouring every step): bit-identical final state
   and the same broken bonds. (fix balance is not used: its rebalancing moves positions by ~1e-18 m,
   which ends bit-identity by itself.)
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import math
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
from common import PLUGIN, PREAMBLE_2D, Tally, fmt, require_host, run_lammps, thermo  # noqa: E402
import hex_layer  # noqa: E402

R, RHO, KN, KS, SIG = 1e-3, 2400.0, 32e9, 16e9, 2.1e6
NX, NY, STEPS = 30, 20, 3000
M = RHO * math.pi * R * R
DT = 0.8 * math.sqrt(M / (6 * (KN + KS)))
COEFF = (f"contact_bond kn {KN!r} ks {KS!r} tensile {SIG!r} shear {SIG!r} friction 0.5 "
         "strength stress thickness 1.0")


def data_without_bonds(path):
    hex_layer.write(path, NX, NY, R)
    text = Path(path).read_text()
    head, rest = text.split("Atoms # bpm/sphere")
    atoms = rest.split("Bonds")[0]
    head = head.replace(f"{len(hex_layer.layer(NX, NY, R)[1])} bonds\n", "0 bonds\n")
    head = head.replace("1 bond types\n", "1 bond types\n6 extra bond per atom\n10 extra special per atom\n")
    Path(path).write_text(head + "Atoms # bpm/sphere" + atoms)


RUN = f"""set group all mass {fmt(M)}
group free type 1
group left type 2
group right type 3
group grips type 2 3
velocity left set -0.05 0 0
velocity right set 0.05 0 0
timestep {fmt(DT)}
neighbor {fmt(R)} bin
fix cd free dembond/cd damping 0.7
fix grip grips dembond/cd driven yes
compute db all dembond/bonds
compute ct all count/type bond
thermo_style custom step c_db[1] c_db[2] c_ct[1] c_db[5]
thermo_modify format float %.17g
thermo 500
"""


def script_created():
    return PREAMBLE_2D.format(cutoff=6 * R) + f"""plugin load {PLUGIN}
read_data layer_nobonds.data
pair_style zero {fmt(3 * R)}
pair_coeff * *
bond_style zero
bond_coeff *
special_bonds lj 0 1 1 coul 0 1 1
create_bonds many all all 1 0.0 {fmt(2.0001 * R)}
special_bonds lj 0 1 1 coul 1 1 1
bond_style dembond break yes
bond_coeff 1 {COEFF}
""" + RUN + f"run {STEPS}\n"


def script_data(ranks, mid, half, probe):
    """Bonds from the data file, loading from the uniform-stretch velocity field. On 2 ranks, half
    way, the cut between the ranks is put 2 um left of atom `probe` (a left grip atom, moving left
    by ~10 um per half), so that it changes rank during the second half, while the bond style
    holds the states."""
    cut = (f"variable cut equal (x[{probe}]-2e-6-xlo)/(xhi-xlo)\nbalance 1.0 x ${{cut}}\n"
           if ranks == 2 else "")
    return PREAMBLE_2D.format(cutoff=6 * R) + f"""processors * * 1
plugin load {PLUGIN}
read_data layer.data
neigh_modify every 1 delay 0 check no
bond_style dembond break yes
bond_coeff 1 {COEFF}
variable vx atom 0.05*(x-{mid!r})/{half!r}
velocity all set v_vx NULL NULL
""" + RUN + f"""run {STEPS // 2}
{cut}run 0
write_dump all custom before.dump id proc modify sort id
run {STEPS - STEPS // 2}
write_dump all custom after.dump id proc modify sort id
write_dump all custom final.dump id x y vx vy omegaz modify sort id format float %.17g
"""


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-usage")
    work.mkdir(parents=True, exist_ok=True)
    n_atoms, n_bonds = hex_layer.write(work / "layer.data", NX, NY, R)
    data_without_bonds(work / "layer_nobonds.data")

    rows = thermo(run_lammps(script_created(), work, "created")[0])
    first, last = rows[0], rows[-1]
    t.check(first["c_db[1]"] == n_bonds and first["c_ct[1]"] == n_bonds,
            f"create_bonds made {int(first['c_db[1]'])} bonds (the layer has {n_bonds}), states created at the first run")
    broken = int(last["c_db[2]"])
    t.check(broken > 0, f"bonds broke under tension: {broken} after {STEPS} steps")
    t.check(last["c_ct[1]"] == n_bonds - broken,
            f"break yes: broken bonds became type 0 ({int(last['c_ct[1]'])} of type 1 left)")
    t.check(last["c_db[5]"] > 0, f"G_micro of the broken bonds kept: {last['c_db[5]']:.6g} J")

    atoms, _ = hex_layer.layer(NX, NY, R)
    xs = [a[0] for a in atoms]
    mid, half = 0.5 * (min(xs) + max(xs)), 0.5 * (max(xs) - min(xs))
    probe = 2    # row 0, second column: a left grip atom, moving left at 0.05 m/s
    finals = {}
    for ranks in (1, 2):
        wd = work / f"r{ranks}"
        wd.mkdir(exist_ok=True)
        (wd / "layer.data").write_text((work / "layer.data").read_text())
        log = run_lammps(script_data(ranks, mid, half, probe), wd, f"data_{ranks}", ranks=ranks)[0]
        rows = thermo(log)
        finals[ranks] = ((wd / "final.dump").read_text().split("ITEM: ATOMS")[1], rows[-1])
        if ranks == 2:
            def proc(name):
                lines = (wd / name).read_text().split("ITEM: ATOMS")[1].split("\n")[1:]
                return dict(tuple(map(int, l.split())) for l in lines if l.strip())
            before, after = proc("before.dump"), proc("after.dump")
            moved = sorted(k for k in before if before[k] != after[k])
    (d1, l1), (d2, l2) = finals[1], finals[2]
    t.check(probe in moved, f"2 ranks: atoms {moved[:6]}{'...' if len(moved) > 6 else ''} changed rank "
            "during the second run (their bond states, held by the bond style, went with them)")
    t.check(l1["c_db[2]"] > 0 and l1["c_db[2]"] == l2["c_db[2]"] and l1["c_ct[1]"] == l2["c_ct[1]"],
            f"1 vs 2 ranks with break yes: {int(l1['c_db[2]'])} broken on both")
    t.check(d1 == d2, "1 vs 2 ranks with break yes: final positions, velocities, spins identical to the bit")
    t.finish()


if __name__ == "__main__":
    main()
