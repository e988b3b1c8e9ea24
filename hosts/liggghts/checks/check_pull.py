"""Check 1: two-sphere pulls in LIGGGHTS (cohesion dembond) against `dembond contact`.

Reference: `dembond contact --dim 3 --radius R` (two spheres, area pi R^2, the 3D update), and
the 2D single contact with the thickness t that makes its area 2 R t the sphere's (t = pi R / 2):
a pull whose direction does not turn is the same path in both. The 3D path's constant
increments (du_n, du_s) are recovered from the whole CSV (each printed u_k = k du brackets du;
the increment is the middle of the brackets' intersection). LIGGGHTS imposes them with dt = 1 s and no
integrator, so the spheres keep their positions and velocities: the two atoms move apart along
the line of centres n = (2, 3, 6)/7 at opposite velocities (du_n), and both spin about n x t at
the same rate, which slides the contact along t = (3, -2, 0)/sqrt(13) (du_s). The forces are read
from the atoms: on atom 1, -F_n n + F_s t; on atom 2 the opposite; torques R F_s (n x t) on both.
The spheres start 2R (1 + 1e-12) apart, inside bond_gap 1e-9: the host's Hooke contact never
acts, the bond carries everything. The linear 60 degree pull is repeated with `model hertz tangential no_history` as the host's
model (another registered variant). The exponential 60 degree pull is repeated with the atoms' ids swapped (the pair runs the
other way: the same forces on the same spheres). The exponential 30 degree pull also runs in two halves through
write_restart / read_restart (the bond states travel in the contact history of the restart file).
"""
import math
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

from common import (DEMBOND, GF, KN, KS, MU, SN, SS, Tally, fmt, preamble, require_host, run_liggghts,
                    thermo)

TOL = 1e-9
R = 5e-3
THICKNESS = math.pi * R / 2.0    # 2 R t = pi R^2
LAWS = ("contact_bond", "linear_softening", "exponential_softening")
ANGLES = (0, 30, 60, 90)
N = [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0]
T = [3.0 / math.sqrt(13.0), -2.0 / math.sqrt(13.0), 0.0]
NXT = [N[1] * T[2] - N[2] * T[1], N[2] * T[0] - N[0] * T[2], N[0] * T[1] - N[1] * T[0]]


def reference(law, angle, dim):
    """`dembond contact`'s path: the 3D pull of two spheres (--dim 3), or the 2D pull of disks
    whose area 2 R t is the spheres' (t = pi R / 2)."""
    geometry = ["--dim", "3"] if dim == 3 else ["--thickness", fmt(THICKNESS)]
    out = subprocess.run([str(DEMBOND), "contact", "--law", law, "--angle", str(angle), "--kn", fmt(KN),
                          "--ks", fmt(KS), "--tensile-strength", fmt(SN), "--shear-strength", fmt(SS),
                          "--friction", fmt(MU), "--fracture-energy", fmt(GF), "--radius", fmt(R)] + geometry,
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
    return float((lo + hi) / 2)


def script(law, du_n, du_s, steps, models="model hooke tangential history", swap=False):
    w = -du_n / 2.0                       # du_n = -(v2 - v1).n dt, dt = 1
    om = [-du_s / (2.0 * R) * c for c in NXT]   # -(r1 w1 + r2 w2) x n = du_s t
    half = R * (1.0 + 1e-12)
    s = preamble(((-0.05,) * 3, (0.05,) * 3), 0.002, law=law, settings="bond_gap 1e-9", models=models)
    order = ((1, 1.0), (2, -1.0)) if swap else ((1, -1.0), (2, 1.0))
    for k, sign in order:
        s += f"create_atoms 1 single {fmt(sign * half * N[0])} {fmt(sign * half * N[1])} {fmt(sign * half * N[2])} units box\n"
    s += f"set atom * diameter {fmt(2 * R)} density 2500\n"
    for k, sign in order:
        s += (f"set atom {k} vx {fmt(sign * w * N[0])} vy {fmt(sign * w * N[1])} vz {fmt(sign * w * N[2])} "
              f"omegax {fmt(om[0])} omegay {fmt(om[1])} omegaz {fmt(om[2])}\n")
    cols = []
    for k in (1, 2):
        for q in ("fx", "fy", "fz", "tqx", "tqy", "tqz"):
            s += f"variable {q}{k} equal {q}[{k}]\n"
            cols.append(f"v_{q}{k}")
    s += f"""timestep 1
thermo_style custom step {" ".join(cols)}
thermo_modify format float %.17g norm no
thermo 1
run {steps}
"""
    return s


def resume_script(law, du_n, du_s, steps, half):
    """The pull's second half from the restart file `half.restart` written after `half` steps:
    the atoms, their velocities and spins and the contact histories (the bond states) come from
    the file; the fix property/global entries, the variables and the pair style are given again,
    with bond_form no."""
    full = script(law, du_n, du_s, steps)
    body = full.split("create_box 1 box\n")[1]
    keep = [l for l in body.splitlines() if not l.startswith(("create_atoms", "set atom"))]
    text = "\n".join(keep).replace(f"run {steps}", f"run {steps - half}")
    text = text.replace("cohesion dembond bond_gap 1e-9", "cohesion dembond bond_gap 1e-9 bond_form no")
    head = full.split("processors")[0]
    return head + "read_restart half.restart\n" + text + "\n"


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def compare(t, name, ref, rows, count=None):
    peak = max(abs(float(r["f_n_n"])) + abs(float(r["f_s_n"])) for r in ref)
    worst, other, n = 0.0, 0.0, 0
    for row in rows:
        k = int(row["Step"])
        f1 = [row["fx1"], row["fy1"], row["fz1"]]
        f2 = [row["fx2"], row["fy2"], row["fz2"]]
        t1 = [row["tqx1"], row["tqy1"], row["tqz1"]]
        t2 = [row["tqx2"], row["tqy2"], row["tqz2"]]
        fn, fs = -dot(f1, N), dot(f1, T)
        r = ref[k]
        worst = max(worst, abs(fn - float(r["f_n_n"])) / peak, abs(fs - float(r["f_s_n"])) / peak)
        # what is not F_n, F_s along t: atom 2's force + atom 1's, the off-plane part, the torques' error
        off = [f1[c] + f2[c] for c in range(3)] + [f1[c] + fn * N[c] - fs * T[c] for c in range(3)]
        off += [(t1[c] - R * fs * NXT[c]) / R for c in range(3)] + [(t2[c] - R * fs * NXT[c]) / R for c in range(3)]
        other = max(other, max(abs(x) for x in off) / peak)
        n += 1
    t.check(n == (count or len(ref)) and worst <= TOL and other <= TOL,
            f"{name}: {n} steps, max |dF|/F_peak = {worst:.2e}, other components/torques {other:.2e} "
            f"(tol {TOL:g}, peak {peak:.6g} N)")
    return worst


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-liggghts-pull")
    table = []
    for law in LAWS:
        for angle in ANGLES:
            name = f"{law} {angle:>2} deg"
            ref, ref2 = reference(law, angle, 3), reference(law, angle, 2)
            du_n = increment(ref, "u_n_m")
            du_s = increment(ref, "u_s_m") if angle else 0.0
            steps = len(ref) - 1
            log, _ = run_liggghts(script(law, du_n, du_s, steps), work, f"pull_{law}_{angle}")
            e3 = compare(t, f"{name} vs --dim 3", ref, thermo(log))
            e2 = compare(t, f"{name} vs 2D, t = pi R/2", ref2, thermo(log))
            table.append((law, angle, e3, e2))
            if law == "linear_softening" and angle == 60:
                other = "model hertz tangential no_history"
                log, _ = run_liggghts(script(law, du_n, du_s, steps, other), work, f"pull_{law}_{angle}_hertz")
                compare(t, f"{name} with {other}", ref, thermo(log))
            if law == "exponential_softening" and angle == 60:
                a = thermo(log)
                b = thermo(run_liggghts(script(law, du_n, du_s, steps, swap=True), work, f"pull_{law}_{angle}_swapped")[0])
                keys = [f"{q}{k}" for q in ("fx", "fy", "fz", "tqx", "tqy", "tqz") for k in (1, 2)]
                d = max(abs(x[q] - y[q.replace("1", "#").replace("2", "1").replace("#", "2")]) for x, y in zip(a, b) for q in keys)
                t.check(len(a) == len(b) and d == 0.0,
                        f"{name} with the atoms' ids swapped: the same forces and torques on the same spheres (max difference {d:.3g})")
            if law == "exponential_softening" and angle == 30:
                half = steps // 2
                run_liggghts(script(law, du_n, du_s, half) + "write_restart half.restart\n", work, "pull_half")
                log2, _ = run_liggghts(resume_script(law, du_n, du_s, steps, half), work, "pull_resumed")
                compare(t, f"{name} resumed from a restart at step {half}", ref, thermo(log2), steps - half + 1)
    print("max |F - F_ref| / F_peak per law and angle, against --dim 3 and against the 2D reference:")
    for law, angle, e3, e2 in table:
        print(f"  {law:<22} {angle:>2} deg  {e3:.2e}  {e2:.2e}")
    t.finish()


if __name__ == "__main__":
    main()
