"""Check 1: two-particle pulls in LAMMPS (bond_style dembond) against `dembond contact`.

For each law at 0, 30 and 60 degrees, `dembond contact` prints its path as CSV (10 significant
digits). The constant increments (du_n, du_s) of that path are recovered from the whole CSV (every
u_k = k du brackets du; the brackets intersect to about 1e-9/k relative), and LAMMPS imposes them:
both atoms driven (fix dembond/cd driven yes, dt = 1 s) at opposite velocities along the line of
centres (du_n) and both spinning at the same rate (du_s = -(w1 r1 + w2 r2) dt), so the line of
centres never turns and the path is the explorer's, step for step. Forces are read through
compute bond/local (b1 = F_n, b2 = F_s, b3 = damage, b4 = broken).

The bond kinematics take du_n from the change of the bond length between the atoms' positions,
which LAMMPS rounds at every step (x += v dt): the path LAMMPS follows is off the explorer's by up
to one ulp of |x| (here ulp(R) = 8.7e-19 m, R = 5 mm) per step (two atoms, half an ulp each),
against increments du_n of 2.7e-10 to 5.4e-10 m, so up to 1.6e-9 to 3.2e-9 of u_n, in the same
direction every step when the velocity's rounding is. Each force is therefore asserted within
TOL of itself plus K_n (k + 1) ulp(R), the most those k roundings can move it (every branch of the
laws is at most K_n steep in u_n); the figures are printed against both.

The exponential-softening 30 degree case also runs in two halves through write_restart/read_restart
(the bond state travels in the restart file) and must give the same forces.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import math
import subprocess
from fractions import Fraction
from pathlib import Path

from common import (DEMBOND, DISC_MASS, PLUGIN, PREAMBLE_2D, Tally, fmt, require_host, run_lammps,
                    thermo, two_particle_data)

TOL = 1e-9
R = 5e-3
KN = 33e9
ULP = math.ulp(R)    # positions are rounded to this at every step
# the library's law keys (dembond_law_kind_key), which `dembond contact --law` and bond_coeff both read
LAWS = ("contact_bond", "linear_softening", "exponential_softening")
# dembond contact's defaults (section 3.1 of the paper)
COEFF = "kn 33e9 ks 16.5e9 tensile 35e3 shear 35e3 friction 0.5 gf 25 strength force thickness 1.0"


def reference(law, angle):
    out = subprocess.run([str(DEMBOND), "contact", "--law", law, "--angle", str(angle)],
                         check=True, capture_output=True, text=True).stdout
    lines = out.strip().splitlines()
    head = lines[0].split(",")
    return [dict(zip(head, l.split(","))) for l in lines[1:]]


def increment(rows, key):
    """The constant increment du behind the printed cumulative values u_k (k = 1..N)."""
    lo, hi = None, None
    for r in rows[1:]:
        k = int(r["step"])
        text = r[key]
        mant, exp = text.lower().split("e")
        digits = len(mant.split(".")[1]) if "." in mant else 0
        u = Fraction(text)
        half = Fraction(1, 2) * Fraction(10) ** (int(exp) - digits)
        slack = abs(u) * k * Fraction(2) ** -52    # rounding of the running sum
        a, b = (u - half - slack) / k, (u + half + slack) / k
        lo = a if lo is None else max(lo, a)
        hi = b if hi is None else min(hi, b)
    if lo > hi:
        raise ValueError(f"inconsistent path for {key}")
    return float((lo + hi) / 2), float((hi - lo) / 2 / max(abs((lo + hi) / 2), Fraction(1, 10**300)))


OUTPUT = """compute bl all bond/local force b1 b2 b3 b4 b5
compute fn all reduce sum c_bl[2] inputs local
compute fs all reduce sum c_bl[3] inputs local
compute dmg all reduce sum c_bl[4] inputs local
compute brk all reduce sum c_bl[5] inputs local
thermo_style custom step c_fn c_fs c_dmg c_brk
thermo_modify format float %.17g
thermo 1
"""


def script(law, du_n, du_s, steps, restart_out=None):
    v = -du_n / 2.0          # du_n = -(v2 - v1) dt, dt = 1
    w = -du_s / (2.0 * R)    # du_s = -(w1 r1 + w2 r2) dt
    s = PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}bond_style dembond
bond_coeff 1 {law} {COEFF}
set atom 1 vx {fmt(-v)}
set atom 2 vx {fmt(v)}
set atom * omega 0 0 {fmt(w)}
timestep 1
fix move all dembond/cd driven yes
""" + OUTPUT + f"run {steps}\n"
    if restart_out:
        s += f"write_restart {restart_out}\n"
    return s


def resume_script(restart_in, steps):
    return PREAMBLE_2D.split("atom_style")[0] + f"""plugin load {PLUGIN}
read_restart {restart_in}
comm_modify vel yes cutoff 0.03
timestep 1
fix move all dembond/cd driven yes
""" + OUTPUT + f"run {steps}\n"


def compare(t, name, ref, rows, offset=0):
    peak = max(abs(float(r["f_n_n"])) + abs(float(r["f_s_n"])) for r in ref)
    worst_rel, worst_abs, worst_bound, n = 0.0, 0.0, 0.0, 0
    for row in rows:
        k = int(row["Step"])
        if k == 0 and offset == 0:
            continue
        r = ref[k]
        for lk, rk in (("c_fn", "f_n_n"), ("c_fs", "f_s_n")):
            a, b = row[lk], float(r[rk])
            d = abs(a - b)
            worst_bound = max(worst_bound, d / (TOL * max(abs(b), 1e-6 * peak) + KN * (k + 1) * ULP))
            worst_abs = max(worst_abs, d / peak)
            if abs(b) > 1e-6 * peak:
                worst_rel = max(worst_rel, d / abs(b))
            elif d > TOL * peak:
                worst_rel = max(worst_rel, d / peak)
        n += 1
    ok = t.check(n == len(ref) - 1 - offset + (1 if offset else 0) and worst_bound <= 1.0,
                 f"{name}: {n} steps, max |dF|/|F| = {worst_rel:.2e}, max |dF|/F_peak = {worst_abs:.2e}, "
                 f"max |dF|/(TOL |F| + K_n (k+1) ulp(R)) = {worst_bound:.2f} (<= 1; TOL {TOL:g})")
    return ok, worst_rel


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-pull")
    work.mkdir(parents=True, exist_ok=True)
    (work / "pull.data").write_text(two_particle_data(R))
    for law in LAWS:
        for angle in (0, 30, 60):
            name = f"{law} {angle:>2} deg"
            ref = reference(law, angle)
            du_n, en = increment(ref, "u_n_m")
            du_s, es = increment(ref, "u_s_m") if angle else (0.0, 0.0)
            steps = len(ref) - 1
            log, _ = run_lammps(script(law, du_n, du_s, steps), work, f"pull_{law}_{angle}")
            rows = thermo(log)
            compare(t, name, ref, rows)
            last = rows[-1]
            if law == "contact_bond":
                t.check(last["c_brk"] == 1.0 and rows[-2]["c_brk"] == 0.0,
                        f"{name}: breaks at the explorer's last step ({steps})")
            else:
                t.check(abs(last["c_dmg"] - float(ref[-1]["damage"])) <= 1e-9,
                        f"{name}: final damage {last['c_dmg']:.9f} = explorer's {ref[-1]['damage']}")
            if law == "exponential_softening" and angle == 30:
                half = steps // 2
                run_lammps(script(law, du_n, du_s, half, restart_out="half.restart"), work, "pull_half")
                log2, _ = run_lammps(resume_script("half.restart", steps - half), work, "pull_resumed")
                rows2 = [r for r in thermo(log2) if r["Step"] >= half]
                compare(t, name + " via restart at step %d" % half, ref, rows2, offset=half)
    t.finish()


if __name__ == "__main__":
    main()
