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
C. The library's names in bond_coeff: a two-particle pull of an exponential bond (the paper's
   section 3.1 bond, opening and sliding, with an unloading/reloading excursion while softened)
   with `inversion paper_newton` and with `inversion paper_newton_from_force` (another start of
   the same Newton-Raphson on Eq. (15), so the same forces to the tolerance's far smaller error);
   write_data writes the method back by its key. Refused, each with its message: an unknown
   inversion key (the library's list of keys in the error), an unknown law, the ABI 2 keyword
   newton_tolerance (replaced by newton_relative_tolerance, a relative tolerance), and the
   library's limits on newton_relative_tolerance and newton_max_iterations; between runs, a
   bond_coeff that changes a law parameter of existing bonds (the state's fingerprint), while one
   that changes the inversion options only is taken.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import ctypes
import math
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
from common import (DISC_MASS, LIBDIR, PLUGIN, PREAMBLE_2D, Tally, fmt, require_host, run_lammps,  # noqa: E402
                    thermo, two_particle_data)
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


# C. The section 3.1 bond (as check_pull.py), opened and slid at constant rates (u_s = u_n/2),
# unloaded by a tenth of the opening reached and reloaded while softened, then on to its break.
PULL_R = 5e-3
PULL_COEFF = ("exponential_softening kn 33e9 ks 16.5e9 tensile 35e3 shear 35e3 friction 0.5 gf 25 "
              "strength force thickness 1.0")
PULL_DU = 35e3 / 33e9 / 40    # u_e/40 per step
PULL_RUNS = ((800, 1.0), (80, -1.0), (80, 1.0), (3000, 1.0))    # (steps, direction)


def pull_script(inversion, data_out=None):
    v = PULL_DU / 2.0        # du_n = -(v2 - v1) dt, dt = 1
    w = PULL_DU / 2 / (2.0 * PULL_R)    # du_s = -(w1 r1 + w2 r2) dt = -du_n/2
    s = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}bond_style dembond
bond_coeff 1 {PULL_COEFF} inversion {inversion}
timestep 1
fix move all dembond/cd driven yes
compute bl all bond/local force b1 b2 b3 b4
compute fn all reduce sum c_bl[2] inputs local
compute fs all reduce sum c_bl[3] inputs local
compute dmg all reduce sum c_bl[4] inputs local
compute brk all reduce sum c_bl[5] inputs local
thermo_style custom step c_fn c_fs c_dmg c_brk
thermo_modify format float %.17g
thermo 1
"""
    for steps, sign in PULL_RUNS:
        s += (f"set atom 1 vx {fmt(-sign * v)}\nset atom 2 vx {fmt(sign * v)}\n"
              f"set atom * omega 0 0 {fmt(-sign * w)}\nrun {steps}\n")
    if data_out:
        s += f"write_data {data_out}\n"
    return s


def refused(work, name, coeff):
    """Run a bond_coeff that must be refused: the ERROR line of the log, or None if it ran."""
    script = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}bond_style dembond
bond_coeff 1 {coeff}
run 0
"""
    try:
        run_lammps(script, work, name)
    except RuntimeError:
        log = (Path(work) / f"{name}.log").read_text()
        return next((l for l in log.splitlines() if l.startswith("ERROR")), "(no ERROR line)")
    return None


def library_keys(function):
    """Every key of a names table of the library (dembond_law_kind_key and the like)."""
    lib = ctypes.CDLL(str(LIBDIR / "libdembond.so"))
    f = getattr(lib, function)
    f.restype, f.argtypes = ctypes.c_char_p, [ctypes.c_uint32]
    return [k.decode() for k in (f(i) for i in range(64)) if k is not None]


def check_names(t, work):
    work.mkdir(parents=True, exist_ok=True)
    (work / "pull.data").write_text(two_particle_data(PULL_R))
    runs = {}
    for inversion in ("paper_newton", "paper_newton_from_force"):
        rows = thermo(run_lammps(pull_script(inversion, f"{inversion}.data"), work, f"pull_{inversion}")[0])
        runs[inversion] = {int(r["Step"]): r for r in rows}    # a step printed twice is the same
    ref, alt = runs["paper_newton"], runs["paper_newton_from_force"]
    steps = sum(n for n, _ in PULL_RUNS)
    peak = max(math.hypot(r["c_fn"], r["c_fs"]) for r in ref.values())
    worst = max(abs(alt[k][c] - ref[k][c]) for k in ref for c in ("c_fn", "c_fs")) / peak
    dmg = max(abs(alt[k]["c_dmg"] - ref[k]["c_dmg"]) for k in ref)
    softened = sum(1 for r in ref.values() if 0 < r["c_dmg"] < 1 and not r["c_brk"])
    broke = next((k for k in sorted(ref) if ref[k]["c_brk"]), None)
    broke_alt = next((k for k in sorted(alt) if alt[k]["c_brk"]), None)
    t.check(sorted(alt) == sorted(ref) == list(range(steps + 1)) and worst <= 1e-9 and dmg <= 1e-9
            and softened > 1000 and broke is not None and broke == broke_alt,
            f"inversion paper_newton_from_force accepted: {steps} steps ({softened} softened, an "
            f"unloading excursion, broken at step {broke} in both), max |dF|/F_peak = {worst:.1e}, "
            f"max |dD| = {dmg:.1e} against paper_newton (tol 1e-9)")
    coeffs = [l for l in (work / "paper_newton_from_force.data").read_text().splitlines()
              if l.startswith("1 exponential_softening")]
    t.check(len(coeffs) == 1 and " inversion paper_newton_from_force" in coeffs[0],
            "write_data writes the law and the method back by their keys: "
            + (coeffs[0][:40] + " ... " + coeffs[0][coeffs[0].index(" inversion"):] if coeffs else "none"))

    methods = library_keys("dembond_inversion_method_key")
    err = refused(work, "unknown_inversion", f"{PULL_COEFF} inversion paper")
    t.check(len(methods) == 5 and err is not None and all(m in err for m in methods),
            f"unknown inversion key refused with the library's {len(methods)} keys: {err}")
    laws = library_keys("dembond_law_kind_key")
    err = refused(work, "unknown_law", PULL_COEFF.replace("exponential_softening", "cohesive_zone"))
    t.check(len(laws) == 3 and err is not None and all(k in err for k in laws),
            f"unknown law refused with the library's {len(laws)} keys: {err}")
    err = refused(work, "newton_tolerance", f"{PULL_COEFF} newton_tolerance 1e-12")
    t.check(err is not None and "newton_relative_tolerance" in err,
            f"the ABI 2 keyword newton_tolerance refused: {err}")
    for key, value in (("newton_relative_tolerance", "2e-3"), ("newton_max_iterations", "1001")):
        err = refused(work, key, f"{PULL_COEFF} {key} {value}")
        t.check(err is not None and "bond_coeff dembond" in err, f"{key} {value} refused: {err}")
    ok = refused(work, "limits_ok", f"{PULL_COEFF} newton_relative_tolerance 1e-3 newton_max_iterations 1000")
    t.check(ok is None, "newton_relative_tolerance 1e-3 and newton_max_iterations 1000 (the limits) accepted")

    # Between runs: the inversion options may change, the law parameters may not (the state's
    # fingerprint, DEMBOND_STATUS_PARAMETER_MISMATCH).
    switched = refused(work, "switch_inversion", f"""{PULL_COEFF}
set atom 1 vx {fmt(-PULL_DU / 2)}
set atom 2 vx {fmt(PULL_DU / 2)}
fix move all dembond/cd driven yes
run 100
bond_coeff 1 {PULL_COEFF} inversion lambert_w newton_relative_tolerance 1e-8
run 100""")
    t.check(switched is None, "between runs: inversion and newton_relative_tolerance changed, the bond goes on")
    err = refused(work, "switch_kn", f"""{PULL_COEFF}
set atom 1 vx {fmt(-PULL_DU / 2)}
set atom 2 vx {fmt(PULL_DU / 2)}
fix move all dembond/cd driven yes
run 100
bond_coeff 1 {PULL_COEFF.replace("kn 33e9", "kn 34e9")}
run 100""")
    t.check(err is not None and "created with other law parameters" in err,
            f"between runs: kn changed for a bond that exists, refused at the next step: {err}")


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
    check_names(t, work / "names")
    t.finish()


if __name__ == "__main__":
    main()
