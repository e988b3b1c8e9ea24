"""Check 5: bond states and settings that must not be lost or corrupted silently.

A. minimize is refused (every force evaluation advances the path-dependent bonds from the
   positions, which a minimizer's line search moves back and forth).
B. write_data + dembond/read_data keeps every bond state to the bit (fix DEMBOND/HISTORY's data
   section): a pulled hexagonal layer with broken (contact bond, break no and break yes) or
   softened (exponential, read back on 2 ranks) bonds is written half way, read back, written
   again (the same file), and continued: the same totals as the run that went on. Bond Coeffs carry every keyword; a
   plain read_data of such a file, or a file written with `write_data nofix`, stops with a
   message that names what to do.
C. 2D masses: read_data's density column gives a 3D sphere's mass, refused with the command that
   sets the 2D disk mass (set density/disc), which gives rho pi R^2 per metre of thickness.
D. Every inversion method of the library (dembond_inversion_method_key) is taken by bond_coeff and
   gives the same softening path as paper_newton.
E. compute dembond/bonds: its group, and bonds turned off or removed by delete_bonds.
F. f_ID of fix dembond/cd (the damping energy) survives write_restart / read_restart.
G. bond_coeff: area <= 0 refused at once; a change of thickness, area or area_kind for a type
   whose bonds have states refused.
H. dembond/import: a line whose atoms do not exist is an error.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import math
import re
import struct
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
from common import (DISC_MASS, PLUGIN, PREAMBLE_2D, Tally, fmt, require_host, run_lammps,  # noqa: E402
                    thermo, two_particle_data)
from check_usage import library_keys  # noqa: E402
import hex_layer  # noqa: E402

R, RHO, KN, KS, SIG = 1e-3, 2400.0, 32e9, 16e9, 2.1e6
NX, NY = 30, 20
M = RHO * math.pi * R * R
DT = 0.8 * math.sqrt(M / (6 * (KN + KS)))
CONTACT = (f"contact_bond kn {KN!r} ks {KS!r} tensile {SIG!r} shear {SIG!r} friction 0.5 "
           "strength stress thickness 1.0")
EXPO = (f"exponential_softening kn {KN!r} ks {KS!r} tensile {SIG!r} shear {SIG!r} friction 0.5 "
        "gf 2 strength stress thickness 1.0 inversion lambert_w newton_relative_tolerance 1e-7 "
        "newton_max_iterations 60")
PULL_R = 5e-3
PULL_COEFF = ("exponential_softening kn 33e9 ks 16.5e9 tensile 35e3 shear 35e3 friction 0.5 gf 25 "
              "strength force thickness 1.0")
PULL_DU = 35e3 / 33e9 / 40    # u_e/40 per step


def first_error(log):
    text = Path(log).read_text() if Path(log).exists() else ""
    return next((l for l in text.splitlines() if l.startswith("ERROR")), "(no ERROR line)")


def attempt(script, work, name, ranks=1):
    """Run a script that may fail: (thermo rows, None) or (None, its ERROR line)."""
    try:
        log = run_lammps(script, work, name, ranks=ranks)[0]
        return thermo(log), None
    except RuntimeError:
        return None, first_error(Path(work) / f"{name}.log")


def layer_setup(bond_style, coeff, read):
    return PREAMBLE_2D.format(cutoff=6 * R) + f"""processors * * 1
plugin load {PLUGIN}
bond_style {bond_style}
{read}
bond_coeff 1 {coeff}
set group all mass {fmt(M)}
"""


def layer_run(restart=False):
    groups = "" if restart else """group free type 1
group left type 2
group right type 3
group grips type 2 3
velocity left set -0.05 0 0
velocity right set 0.05 0 0
"""
    return groups + f"""timestep {fmt(DT)}
neighbor {fmt(R)} bin
fix cd free dembond/cd damping 0.7
fix grip grips dembond/cd driven yes
compute db all dembond/bonds
compute ct all count/type bond
thermo_style custom step c_db[1] c_db[2] c_db[3] c_db[4] c_db[5] c_db[8] c_ct[1] f_cd
thermo_modify format float %.17g
thermo 100
"""


def section(path):
    """The DembondHistory lines of a data file, by atom."""
    text = Path(path).read_text()
    if "\nDembondHistory\n" not in text:
        return {}
    body = text.split("\nDembondHistory\n")[1].strip().splitlines()
    return {int(l.split()[0]): l for l in body if l.strip()}


def bond_coeffs(path):
    text = Path(path).read_text()
    return text.split("Bond Coeffs")[1].split("\n\n")[1].strip() if "Bond Coeffs" in text else ""


def check_minimize(t, work):
    (work / "pull.data").write_text(two_particle_data(PULL_R))
    script = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}bond_style dembond
bond_coeff 1 {PULL_COEFF}
set atom 1 vx {fmt(-PULL_DU / 2)}
set atom 2 vx {fmt(PULL_DU / 2)}
timestep 1
fix move all dembond/cd driven yes
run 10
minimize 0 0 10 10
"""
    _, err = attempt(script, work, "minimize")
    t.check(err is not None and "minimize is not supported" in err, f"minimize refused: {err}")


def round_trip(t, work, name, bond_style, coeff, steps, ranks=1):
    """Run `steps`, write_data, run `steps` more (the reference); read the file back in a new
    LAMMPS, write it again, run the same `steps`."""
    wd = work / name
    wd.mkdir(parents=True, exist_ok=True)
    hex_layer.write(wd / "layer.data", NX, NY, R)
    ref, err = attempt(layer_setup(bond_style, coeff, "read_data layer.data") + layer_run()
                       + f"run {steps}\nwrite_data half.data\nwrite_data nofix.data nofix\n"
                       + f"run {steps}\n", wd, "reference")
    if err:
        t.check(False, f"{name}: reference run failed: {err}")
        return
    back, err = attempt(PREAMBLE_2D.format(cutoff=6 * R) + f"""processors * * 1
plugin load {PLUGIN}
bond_style {bond_style}
dembond/read_data half.data
write_data again.data
""" + layer_run(restart=True).replace("fix cd free", "group free type 1\ngroup grips type 2 3\nfix cd free")
        + f"run {steps}\n", wd, "read_back", ranks=ranks)
    if err:
        t.check(False, f"{name}: read back failed: {err}")
        return
    a, b = section(wd / "half.data"), section(wd / "again.data")
    nblocks = sum(int(l.split()[1]) for l in a.values())
    same_coeffs = bond_coeffs(wd / "half.data") == bond_coeffs(wd / "again.data")
    half = next(r for r in ref if int(r["Step"]) == steps)
    t.check(len(a) == NX * NY and a == b and same_coeffs and nblocks > 0,
            f"{name}: write_data -> dembond/read_data -> write_data: the {len(a)} atoms' "
            f"{nblocks} state blocks and the Bond Coeffs written back identically (shortest round-trip "
            f"digits: the same doubles); at the write {int(half['c_db[1]'])} bonds, {int(half['c_db[2]'])} "
            f"broken, {int(half['c_db[3]'])} softened, U = {half['c_db[4]']:.9g} J, "
            f"G = {half['c_db[5]']:.9g} J")
    r_end, b_end = ref[-1], back[-1]
    start = back[0]
    dg = abs(start["c_db[5]"] - half["c_db[5]"]) / max(half["c_db[5]"], 1e-300)
    t.check(all(start[c] == half[c] for c in ("c_db[1]", "c_db[2]", "c_db[3]")) and dg <= 1e-12,
            f"{name}: after read back the same counts and G_micro as at the write "
            f"({int(start['c_db[2]'])} broken, {int(start['c_db[3]'])} softened, "
            f"G = {start['c_db[5]']:.12g} J, {dg:.1e} apart: summed over {ranks} rank(s); tol 1e-12)")
    cols = ("c_db[4]", "c_db[5]", "c_db[8]")
    worst = max(abs(b_end[c] - r_end[c]) / max(abs(r_end[c]), 1e-300) for c in cols)
    t.check(b_end["c_db[2]"] == r_end["c_db[2]"] and b_end["c_db[3]"] == r_end["c_db[3]"]
            and worst <= 1e-9,
            f"{name}: {steps} more steps after read back: {int(b_end['c_db[2]'])} broken, "
            f"{int(b_end['c_db[3]'])} softened as the run that went on "
            f"({int(r_end['c_db[2]'])}, {int(r_end['c_db[3]'])}); U, G, friction work within "
            f"{worst:.1e} (tol 1e-9)")
    return wd


def check_data_files(t, work):
    round_trip(t, work, "contact_break_no", "dembond", CONTACT, 1500)
    round_trip(t, work, "contact_break_yes", "dembond break yes", CONTACT, 1500)
    wd = round_trip(t, work, "exponential_2_ranks", "dembond", EXPO, 1500, ranks=2)
    if wd is None:
        return
    line = bond_coeffs(wd / "half.data")
    keys = set(line.split()[2::2])
    need = {"kn", "ks", "tensile", "shear", "friction", "gf", "strength", "thickness", "area_kind",
            "inversion", "newton_relative_tolerance", "newton_max_iterations", "history"}
    t.check(need <= keys and "inversion lambert_w" in line and "newton_relative_tolerance 1e-07" in line
            and "newton_max_iterations 60" in line,
            f"Bond Coeffs carry every keyword: {line}")
    script = PREAMBLE_2D.format(cutoff=6 * R) + f"""plugin load {PLUGIN}
bond_style dembond
read_data half.data
"""
    _, err = attempt(script, wd, "plain_read")
    t.check(err is not None and "dembond/read_data" in err,
            f"plain read_data of a file with states stops, naming the command: {err}")
    rows, err = attempt(script.replace("read_data half.data", "dembond/read_data layer.data")
                        + f"bond_coeff 1 {CONTACT}\n" + DISC_MASS + "compute db all dembond/bonds\nthermo_style custom step c_db[1] c_db[2]\nrun 0\n",
                        wd, "fresh_read")
    log = (wd / "fresh_read.log").read_text() if err is None else ""
    t.check(err is None and "layer.data has no bond states" in log and rows[0]["c_db[1]"] == len(hex_layer.layer(NX, NY, R)[1])
            and rows[0]["c_db[2]"] == 0,
            f"dembond/read_data of a data file without states (a fresh model): read, its "
            f"{int(rows[0]['c_db[1]']) if rows else 0} bonds created at the first run ({err})")
    _, err = attempt(script.replace("read_data half.data", "dembond/read_data nofix.data"), wd, "nofix_read")
    t.check(err is not None and "nofix" in err and "lost" in err,
            f"a file written with write_data nofix stops dembond/read_data: {err}")


def check_masses(t, work):
    r = 1.5e-3
    (work / "small.data").write_text(two_particle_data(r))
    base = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data small.data
variable m equal mass[1]
print "read_data mass ${{m}}"
EXTRAbond_style dembond STYLE
bond_coeff 1 {PULL_COEFF}
run 0
print "run mass ${{m}}"
"""
    def script(extra, style):
        return base.replace("EXTRA", extra).replace("STYLE", style)
    _, err = attempt(script("", ""), work, "mass_3d")
    sphere = 4.0 / 3.0 * math.pi * r ** 3 * 2400.0
    t.check(err is not None and "density/disc" in err and "mass_check no" in err,
            f"2D disks with read_data's sphere mass ({sphere:.3e} kg) refused: {err}")
    rows, err = attempt(script(DISC_MASS, ""), work, "mass_disc")
    log = (work / "mass_disc.log").read_text() if err is None else ""
    got = [float(x) for x in re.findall(r"^run mass (\S+)", log, re.M)]
    want = 2400.0 * math.pi * r * r
    t.check(err is None and got and abs(got[0] - want) <= 1e-12 * want,
            f"set group all density/disc 2400: m = {got[0] if got else float('nan'):.6e} kg, "
            f"rho pi R^2 = {want:.6e} kg per metre of thickness (R = {r} m); accepted")
    _, err = attempt(script("", "mass_check no"), work, "mass_nocheck")
    t.check(err is None, f"bond_style dembond mass_check no: the sphere mass accepted ({err})")


def pull_script(coeff, steps, extra=""):
    v = PULL_DU / 2.0
    w = PULL_DU / 2 / (2.0 * PULL_R)
    return PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}bond_style dembond
bond_coeff 1 {coeff}
timestep 1
fix move all dembond/cd driven yes
compute bl all bond/local b1 b2 b3 b4
compute fn all reduce sum c_bl[1] inputs local
compute fs all reduce sum c_bl[2] inputs local
compute dmg all reduce sum c_bl[3] inputs local
thermo_style custom step c_fn c_fs c_dmg
thermo_modify format float %.17g
thermo 10
set atom 1 vx {fmt(-v)}
set atom 2 vx {fmt(v)}
set atom * omega 0 0 {fmt(-w)}
run {steps}
{extra}"""


def check_inversions(t, work):
    methods = library_keys("dembond_inversion_method_key")
    runs = {}
    for m in methods:
        rows, err = attempt(pull_script(f"{PULL_COEFF} inversion {m}", 600, f"write_data inv_{m}.data\n"),
                            work, f"inv_{m}")
        written = bond_coeffs(work / f"inv_{m}.data") if err is None else ""
        runs[m] = (rows, err, f" inversion {m} " in written)
    ref = runs.get("paper_newton", (None,))[0]
    for m in methods:
        rows, err, written = runs[m]
        if err or not ref:
            t.check(False, f"inversion {m}: {err}")
            continue
        peak = max(math.hypot(r["c_fn"], r["c_fs"]) for r in ref)
        worst = max(abs(a[c] - b[c]) for a, b in zip(rows, ref) for c in ("c_fn", "c_fs")) / peak
        dmg = max(abs(a["c_dmg"] - b["c_dmg"]) for a, b in zip(rows, ref))
        t.check(len(rows) == len(ref) and rows[-1]["c_dmg"] > 0.1 and worst <= 1e-6 and dmg <= 1e-6
                and written,
                f"inversion {m}: accepted, final damage {rows[-1]['c_dmg']:.9f}, max |dF|/F_peak = "
                f"{worst:.1e}, max |dD| = {dmg:.1e} against paper_newton (tol 1e-6); written back")
    t.check(len(methods) == 5, f"the library's {len(methods)} inversion keys: {', '.join(methods)}")


def check_compute(t, work):
    wd = work / "compute"
    wd.mkdir(parents=True, exist_ok=True)
    n_atoms, n_bonds = hex_layer.write(wd / "layer.data", NX, NY, R)
    atoms, bonds = hex_layer.layer(NX, NY, R)
    xs = [a[0] for a in atoms]
    cut = 0.5 * (min(xs) + max(xs))
    inside = {k + 1 for k, a in enumerate(atoms) if a[0] < cut}
    in_group = sum(1 for a, b in bonds if a in inside and b in inside)
    quarter = set(range(1, n_atoms // 4 + 1))
    # delete_bonds acts on the bonds whose atoms are both in its group
    left_on = sum(1 for a, b in bonds if not (a in quarter and b in quarter))
    left = sum(1 for a, b in bonds if not (a in quarter and b in quarter) and not (a in inside and b in inside))
    script = layer_setup("dembond", CONTACT, "read_data layer.data") + f"""variable cut equal {cut!r}
region half block INF ${{cut}} INF INF INF INF
group half region half
group quarter id <= {n_atoms // 4}
""" + layer_run() + """compute dh half dembond/bonds
thermo_style custom step c_db[1] c_dh[1] c_ct[1]
run 0
delete_bonds quarter bond 1
run 0
delete_bonds half bond 1 remove
run 0
"""
    rows, err = attempt(script, wd, "compute")
    if err:
        t.check(False, f"compute dembond/bonds script failed: {err}")
        return
    first, off, removed = rows[0], rows[1], rows[2]
    t.check(first["c_db[1]"] == n_bonds and first["c_dh[1]"] == in_group,
            f"compute dembond/bonds: {int(first['c_db[1]'])} bonds in group all (the layer has "
            f"{n_bonds}), {int(first['c_dh[1]'])} with both atoms in group half ({in_group} expected)")
    t.check(off["c_db[1]"] == left_on and removed["c_db[1]"] == left and removed["c_ct[1]"] < off["c_ct[1]"],
            f"delete_bonds: {n_bonds - left_on} bonds turned off (group quarter), then those of group "
            f"half removed: {int(off['c_db[1]'])} and {int(removed['c_db[1]'])} bonds counted "
            f"({left_on} and {left} left in the bond lists; count/type bond, which still counts "
            f"turned-off bonds: {int(off['c_ct[1]'])}, {int(removed['c_ct[1]'])})")


def check_damping_restart(t, work):
    wd = work / "restart"
    wd.mkdir(parents=True, exist_ok=True)
    hex_layer.write(wd / "layer.data", NX, NY, R)
    a, err = attempt(layer_setup("dembond", CONTACT, "read_data layer.data") + layer_run()
                     + "run 600\nwrite_restart half.restart\nrun 600\n", wd, "straight")
    if err:
        t.check(False, f"damping restart: {err}")
        return
    b, err = attempt(PREAMBLE_2D.split("atom_style")[0] + f"""plugin load {PLUGIN}
read_restart half.restart
comm_modify vel yes cutoff {6 * R!r}
""" + layer_run(restart=True) + "run 0\nrun 600\n", wd, "restarted", ranks=2)
    if err:
        t.check(False, f"damping restart: {err}")
        return
    at_write = next(r for r in a if int(r["Step"]) == 600)["f_cd"]
    rel = abs(b[-1]["f_cd"] - a[-1]["f_cd"]) / a[-1]["f_cd"]
    t.check(at_write > 0 and b[0]["f_cd"] == at_write and rel <= 1e-12,
            f"fix dembond/cd f_ID through write_restart / read_restart (1 -> 2 ranks): "
            f"{at_write:.12g} J at the write and after the read, {b[-1]['f_cd']:.12g} J vs "
            f"{a[-1]['f_cd']:.12g} J after 600 more steps ({rel:.1e}, tol 1e-12)")


def check_coeff_changes(t, work):
    for name, coeff, want in (("area_zero", f"{PULL_COEFF} area 0", "area must be > 0"),
                              ("area_negative", f"{PULL_COEFF} area -1e-3", "area must be > 0")):
        script = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
bond_style dembond
bond_coeff 1 {coeff}
"""
        _, err = attempt(script, work, name)
        t.check(err is not None and want in err and "bond_coeff" in err, f"{name}: refused at bond_coeff: {err}")
    for name, change in (("thickness", "thickness 2.0"), ("area", "area 1e-4"), ("area_kind", "area_kind sphere")):
        coeff = PULL_COEFF.replace("thickness 1.0", change) if name == "thickness" else f"{PULL_COEFF} {change}"
        _, err = attempt(pull_script(PULL_COEFF, 50, f"bond_coeff 1 {coeff}\nrun 10\n"), work, f"change_{name}")
        t.check(err is not None and "cannot change" in err, f"a later bond_coeff changing {name} refused: {err}")
    _, err = attempt(pull_script(PULL_COEFF, 50, f"bond_coeff 1 {PULL_COEFF}\nrun 10\n"), work, "change_none")
    t.check(err is None, f"a later bond_coeff with the same geometry accepted ({err})")


def check_import(t, work):
    rows, err = attempt(pull_script(PULL_COEFF, 200, "write_data state.data\n"), work, "export_source")
    if err:
        t.check(False, f"import source: {err}")
        return
    line = section(work / "state.data")[1].split()
    state = [float(x) for x in line[4:4 + 16]]
    hexs = " ".join(struct.pack('>d', x).hex() for x in state)
    (work / "one.txt").write_text(f"b 0 1 {hexs}\n")
    (work / "missing.txt").write_text(f"b 0 1 {hexs}\nb 5 6 {hexs}\n")
    base = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}bond_style dembond
bond_coeff 1 {PULL_COEFF}
dembond/import {{file}}
compute bl all bond/local b1 b2
compute fn all reduce sum c_bl[1] inputs local
thermo_style custom step c_fn
thermo_modify format float %.17g
run 0
"""
    got, err = attempt(base.format(file="one.txt"), work, "import_one")
    log = (work / "import_one.log").read_text() if err is None else ""
    t.check(err is None and "1 bond states from one.txt (2 atom copies)" in log
            and got[0]["c_fn"] == rows[-1]["c_fn"],
            f"dembond/import of a state written by LAMMPS: F_n = {got[0]['c_fn'] if got else 0:.12g} N, "
            f"as at its write ({rows[-1]['c_fn']:.12g} N)")
    _, err = attempt(base.format(file="missing.txt"), work, "import_missing")
    t.check(err is not None and "1 of the 2 bond lines" in err and "particles 5 and 6" in err,
            f"an import line whose atoms do not exist is an error: {err}")
    _, err = attempt(base.format(file="one.txt tag_offset 10"), work, "import_offset")
    t.check(err is not None and "do not exist" in err, f"a wrong tag_offset is an error: {err}")


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-state")
    work.mkdir(parents=True, exist_ok=True)
    (work / "pull.data").write_text(two_particle_data(PULL_R))
    check_minimize(t, work)
    check_data_files(t, work)
    check_masses(t, work)
    check_inversions(t, work)
    check_compute(t, work)
    check_damping_restart(t, work)
    check_coeff_changes(t, work)
    check_import(t, work)
    t.finish()


if __name__ == "__main__":
    main()
