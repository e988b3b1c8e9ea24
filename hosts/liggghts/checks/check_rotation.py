"""Check 3: a sheared bond carried through a rigid rotation (dembond_bond_project_shear).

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
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

from common import KS, SS, Tally, fmt, preamble, require_host, run_liggghts, thermo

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


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-liggghts-rotation")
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
