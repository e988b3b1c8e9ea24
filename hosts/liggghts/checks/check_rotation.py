"""Check 3: the 3D shear vector. First the explorer's turning path (`dembond contact --dim 3 --path
turning`: a bond preloaded at 30 degrees, then opened while its shear displacement turns on a
circle in the tangent plane), imposed step by step. Then a sheared bond carried through a rigid
rotation (dembond_bond_project_shear).

Two touching spheres (R = 5 mm, contact bond) along n = (2, 3, 6)/7. First both spin (positions
fixed, dt = 1 s) so the contact slides by 0.3 S_s/K_s along s = (a + e)/sqrt(2), where
a = (3, -2, 0)/sqrt(13) is perpendicular to n and e = a x n. Then fix move rotate turns the pair
rigidly by 90 degrees about a through its midpoint (velocities and spins set by the fix), in 2000
steps. A rigid motion gives no increments: the shear force must keep its magnitude and turn with
the pair. Each step's projection into the new tangent plane keeps the part of the force in the
plane of rotation exact and tilts it towards the axis by O(dtheta^2): over the quarter turn the
direction may be off by about (pi/2)^2/(2 * 2000) * sin(2 * 45 deg)/2 = 3e-4. The spheres are
2R (1 + 1e-12) apart and the lever arms are the radii, so the rigid turn slides the contact by
(pi/2)(r - 2R) = 1.6e-14 m: |F| may change by K_s * 1.6e-14 m = 2.6e-4 N (2.5e-8 of it).
"""
import math
import subprocess
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

from common import DEMBOND, GF, KN, KS, MU, SN, SS, Tally, fmt, preamble, require_host, run_liggghts, thermo

R = 5e-3
N = [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0]
A = [3.0 / math.sqrt(13.0), -2.0 / math.sqrt(13.0), 0.0]
E = [A[1] * N[2] - A[2] * N[1], A[2] * N[0] - A[0] * N[2], A[0] * N[1] - A[1] * N[0]]
S = [(A[c] + E[c]) / math.sqrt(2.0) for c in range(3)]
SLIDE_STEPS, TURN_STEPS = 100, 2000


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def script():
    du = 0.3 * SS / KS / SLIDE_STEPS
    sxn = cross(S, N)
    om = [-du / (2.0 * R) * c for c in cross(N, S)]   # -(r1 w1 + r2 w2) x n = du s
    assert max(abs(x) for x in sxn) > 0
    half = R * (1.0 + 1e-12)
    s = preamble(((-0.05,) * 3, (0.05,) * 3), 0.002, law="contact_bond", settings="bond_gap 1e-9")
    for sign in (-1.0, 1.0):
        s += f"create_atoms 1 single {fmt(sign * half * N[0])} {fmt(sign * half * N[1])} {fmt(sign * half * N[2])} units box\n"
    s += f"set atom * diameter {fmt(2 * R)} density 2500\n"
    s += f"set atom * omegax {fmt(om[0])} omegay {fmt(om[1])} omegaz {fmt(om[2])}\n"
    cols = []
    for q in ("fx", "fy", "fz", "x", "y", "z"):
        s += f"variable {q}1 equal {q}[1]\nvariable {q}2 equal {q}[2]\n"
        cols += [f"v_{q}1", f"v_{q}2"]
    s += f"""timestep 1
thermo_style custom step {" ".join(cols)}
thermo_modify format float %.17g norm no
thermo {SLIDE_STEPS}
run {SLIDE_STEPS}
set atom * omegax 0 omegay 0 omegaz 0
fix turn all move rotate 0 0 0 {fmt(A[0])} {fmt(A[1])} {fmt(A[2])} {fmt(4.0 * TURN_STEPS)}
thermo {TURN_STEPS}
run {TURN_STEPS}
"""
    return s


TURN_STEPS_CLI = 500
# The turning path's increments are differences of displacements printed to 10 digits (each up to
# 5e-10 relative off); they telescope, but the softening law follows the path, not only its end:
# measured 7.3e-10 with 500 steps, 1.0e-9 with 1000 and 1.1e-9 with 2000.
TURN_TOL = 2e-9


def turning_reference(law):
    out = subprocess.run([str(DEMBOND), "contact", "--dim", "3", "--path", "turning", "--law", law, "--angle", "30",
                          "--kn", fmt(KN), "--ks", fmt(KS), "--tensile-strength", fmt(SN), "--shear-strength", fmt(SS),
                          "--friction", fmt(MU), "--fracture-energy", fmt(GF), "--radius", fmt(R),
                          "--steps", str(TURN_STEPS_CLI)], check=True, capture_output=True, text=True).stdout
    lines = out.strip().splitlines()
    head = lines[0].split(",")
    return [dict(zip(head, l.split(","))) for l in lines[1:]]


def turning_script(ref):
    """The explorer's turning path step by step: its e_3 is our n, e_1 our A, e_2 our n x A. Each
    step's increments are the differences of its printed displacements (they telescope, so the
    path stays within the print's rounding), imposed through velocities along n and spins, one
    `run 1 pre no post no` per step."""
    half = R * (1.0 + 1e-12)
    b = cross(N, A)
    s = preamble(((-0.05,) * 3, (0.05,) * 3), 0.002, law="exponential_softening", settings="bond_gap 1e-9")
    for sign in (-1.0, 1.0):
        s += f"create_atoms 1 single {fmt(sign * half * N[0])} {fmt(sign * half * N[1])} {fmt(sign * half * N[2])} units box\n"
    s += f"set atom * diameter {fmt(2 * R)} density 2500\n"
    for q in ("fx", "fy", "fz"):
        s += f"variable {q}1 equal {q}[1]\n"
    s += "timestep 1\nthermo_style custom step v_fx1 v_fy1 v_fz1\nthermo_modify format float %.17g norm no\nthermo 1\nrun 0\n"
    prev = ref[0]
    for row in ref[1:]:
        du_n = float(row["u_n_m"]) - float(prev["u_n_m"])
        d1 = float(row["u_s1_m"]) - float(prev["u_s1_m"])
        d2 = float(row["u_s2_m"]) - float(prev["u_s2_m"])
        d = [d1 * A[c] + d2 * b[c] for c in range(3)]
        om = [-x / (2.0 * R) for x in cross(N, d)]    # -(r1 w1 + r2 w2) x n = d
        w = -du_n / 2.0
        for k, sign in ((1, -1.0), (2, 1.0)):
            s += (f"set atom {k} vx {fmt(sign * w * N[0])} vy {fmt(sign * w * N[1])} vz {fmt(sign * w * N[2])} "
                  f"omegax {fmt(om[0])} omegay {fmt(om[1])} omegaz {fmt(om[2])}\n")
        s += "run 1 pre no post no\n"
        prev = row
    return s


def check_turning(t, work):
    ref = turning_reference("exponential_softening")
    rows = {int(r["Step"]): r for r in thermo(run_liggghts(turning_script(ref), work, "turning")[0])}
    b = cross(N, A)
    peak = max(math.hypot(float(r["f_n_n"]), float(r["f_s_n"])) for r in ref)
    worst, n = 0.0, 0
    for r in ref:
        k = int(r["step"])
        if k not in rows:
            continue
        f = [rows[k]["fx1"], rows[k]["fy1"], rows[k]["fz1"]]
        fn = -sum(f[c] * N[c] for c in range(3))
        f1, f2 = sum(f[c] * A[c] for c in range(3)), sum(f[c] * b[c] for c in range(3))
        worst = max(worst, abs(fn - float(r["f_n_n"])) / peak, abs(f1 - float(r["f_s1_n"])) / peak,
                    abs(f2 - float(r["f_s2_n"])) / peak)
        n += 1
    t.check(n == len(ref) and worst <= TURN_TOL,
            f"turning path (exponential, 30 deg, preload 0.5, shear turning 90 deg per u_e0; {n} steps) "
            f"against dembond contact --dim 3 --path turning: max |dF|/F_peak = {worst:.2e} (tol {TURN_TOL:g})")


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-liggghts-rotation")
    check_turning(t, work)
    rows = thermo(run_liggghts(script(), work, "rotation")[0])
    f0 = [rows[1][f"f{c}1"] for c in "xyz"]          # after the slide
    f1 = [rows[-1][f"f{c}1"] for c in "xyz"]         # after the quarter turn
    d = [rows[-1][f"{c}2"] - rows[-1][f"{c}1"] for c in "xyz"]
    r = math.sqrt(sum(x * x for x in d))
    n1 = [x / r for x in d]
    mag0 = math.sqrt(sum(x * x for x in f0))
    want0 = 0.3 * SS
    t.check(abs(mag0 - want0) <= 1e-9 * want0 and abs(sum(f0[c] * N[c] for c in range(3))) <= 1e-9 * want0,
            f"after the slide: |F_s| = {mag0:.10g} N (0.3 S_s = {want0:g} N), normal part "
            f"{sum(f0[c] * N[c] for c in range(3)):.2e} N")
    # the slid force turned by 90 degrees about A (Rodrigues): F a a + (A x F)
    fa = sum(f0[c] * A[c] for c in range(3))
    want = [fa * A[c] + cross(A, f0)[c] for c in range(3)]
    want_n = [E[c] for c in range(3)]   # n turned by 90 degrees about A is A x n = E
    dn = max(abs(n1[c] - want_n[c]) for c in range(3))
    mag1 = math.sqrt(sum(x * x for x in f1))
    fn = -sum(f1[c] * n1[c] for c in range(3))
    ddir = max(abs(f1[c] / mag1 - want[c] / mag0) for c in range(3))
    t.check(dn <= 1e-9, f"the pair turned by 90 degrees: |n - A x n0| = {dn:.2e}")
    t.check(abs(mag1 - mag0) <= 1e-7 * mag0 and abs(fn) <= 1e-9 * mag0,
            f"after the turn: |F| = {mag1:.12g} N (before {mag0:.12g} N, change {abs(mag1 - mag0) / mag0:.2e} <= 1e-7), F_n = {fn:.2e} N")
    t.check(ddir <= 1e-3, f"the shear force turned with the pair: direction off by {ddir:.2e} (<= 1e-3)")
    t.finish()


if __name__ == "__main__":
    main()
