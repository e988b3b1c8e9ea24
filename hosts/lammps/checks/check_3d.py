"""Check 5: the plugin in 3D (dimension 3, atom_style bpm/sphere) and its positions-based kinematics.

A. Two-sphere pulls, each law at 0, 30, 60 and 90 degrees, the bond along e = (1,2,3)/|.| and the
   shear along a tangent s that is no axis either: both atoms driven (dembond/cd driven yes, dt =
   1 s) at opposite velocities along e (du_n) and spun at the same rate about n x s (du_s =
   -(r1 w1 + r2 w2) x n dt), so the line of centres never turns. Reference: the explorer in 3D,
   `dembond contact --dim 3` (area pi R^2, the 3D update, the shear along a fixed tangent; the
   CSV is the 2D one). Its path has 200 increments (--steps 200): positions
   are rounded to ulp(R) per step, K_n ulp(R) k stays below 2e-10 of the peak. Asserted per step
   within 1e-9 of the peak: F_n, the shear force vector (from atom 2's force: F_n n - F_s), its
   direction s and atom 2's torque R n x F_s.
B. Turning shear: a shear force stored by spins, then the pair turned rigidly by fix move rotate
   (positions and spins) about the origin: about n x s (the force in the plane of the turn) and
   about n itself (a twist): F_s = Rot(t) F_s0 to 1e-9, |F_s| kept; about a general axis: |F_s|
   kept, the direction converging to Rot(t) F_s0 at first order in the step's angle (1e-3 and
   1e-4 rad). The explorer's turning path (`dembond contact --dim 3 --path turning`, each law:
   a preload at 30 degrees, then an opening while the shear displacement turns on a circle),
   imposed by velocities and spins step by step: F_n and both components of F_s within 1e-9 of
   the peak. Then driven translations and spins of both atoms in all directions, an exponential
   bond into softening, against a ctypes replay of libdembond with the same kinematics
   (dembond_bond_project_shear, dembond_bond_update_3d).
C. Motion that velocities do not carry, between runs: displace_atoms by 100 nm along the bond
   (F_n = -K_n 1e-7 m, 2D and 3D) and across it (F_s = K_s 1e-7 m), change_box ... remap (scale
   1 + 1e-5 about the centre) and, during a run, fix deform ... remap x. Refused with their
   messages: a relative jump of more than half the bond's length between two updates (which the
   incremental kinematics cannot follow), and fix dembond/cd inertia disk in 3D.
D. An FCC block of spheres bonded by create_bonds, pulled obliquely by driven grips, with
   fix nve/sphere and with fix dembond/cd (damping 0.7, inertia sphere) on 1 and 2 ranks: the
   final positions, velocities and spins identical to the bit.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import ctypes as C
import math
import subprocess
from pathlib import Path

from common import DEMBOND, PLUGIN, REPO, Tally, fmt, require_host, run_lammps, thermo

sys.path.insert(0, str(REPO / "hosts" / "yade"))
import dembond_ctypes as DC  # noqa: E402

from check_pull import increment  # noqa: E402

R = 5e-3
KN, KS, S, GF = 33e9, 16.5e9, 35e3, 2500.0
LAWS = ("contact_bond", "linear_softening", "exponential_softening")
COEFF = f"kn {KN!r} ks {KS!r} tensile {S!r} shear {S!r} friction 0.5 gf {GF!r} strength force"
TOL = 1e-9


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def rotate(v, axis, theta):
    """Rodrigues: v turned by theta about the unit axis."""
    c, s = math.cos(theta), math.sin(theta)
    kxv, kv = cross(axis, v), dot(axis, v)
    return [v[i] * c + kxv[i] * s + axis[i] * kv * (1 - c) for i in range(3)]


E = unit([1.0, 2.0, 3.0])
SD = unit(cross(E, [1.0, -1.0, 0.5]))    # a tangent, no axis either
W = cross(E, SD)                          # n x s: the spin axis that slides along s

PREAMBLE = """units si
dimension {dim}
boundary f f {zb}
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {cutoff!r}
special_bonds lj 0 1 1 coul 1 1 1
"""

OUTPUT = """group b id 2
compute bl all bond/local b1 b2 b3 b4
compute fn all reduce sum c_bl[1] inputs local
compute fs all reduce sum c_bl[2] inputs local
compute dmg all reduce sum c_bl[3] inputs local
compute tq all property/atom tqx tqy tqz
compute fb b reduce sum fx fy fz
compute tb b reduce sum c_tq[1] c_tq[2] c_tq[3]
variable x1 equal x[1]
variable y1 equal y[1]
variable z1 equal z[1]
variable x2 equal x[2]
variable y2 equal y[2]
variable z2 equal z[2]
thermo_style custom step c_fn c_fs c_dmg c_fb[1] c_fb[2] c_fb[3] c_tb[1] c_tb[2] c_tb[3] v_x1 v_y1 v_z1 v_x2 v_y2 v_z2
thermo_modify format float %.17g
thermo {every}
"""


def pair_data(xa, xb, radius=R, dim=3):
    zbox = "-0.05 0.05" if dim == 3 else "-0.5 0.5"
    return f"""two spheres

2 atoms
1 bonds
1 atom types
1 bond types

-0.05 0.05 xlo xhi
-0.05 0.05 ylo yhi
{zbox} zlo zhi

Atoms # bpm/sphere

1 1 1 {fmt(2 * radius)} 2400 {fmt(xa[0])} {fmt(xa[1])} {fmt(xa[2])}
2 1 1 {fmt(2 * radius)} 2400 {fmt(xb[0])} {fmt(xb[1])} {fmt(xb[2])}

Bonds

1 1 1 2
"""


def head(law, data, dim=3, coeff=None):
    return PREAMBLE.format(dim=dim, zb="f" if dim == 3 else "p", cutoff=0.03) + f"""plugin load {PLUGIN}
read_data {data}
{"set group all density/disc 2400" if dim == 2 else ""}
bond_style dembond
bond_coeff 1 {law} {coeff or COEFF}
timestep 1
"""


def vec_cmd(atom, key, v):
    names = {"v": ("vx", "vy", "vz"), "omega": None}
    if key == "omega":
        return f"set atom {atom} omega {fmt(v[0])} {fmt(v[1])} {fmt(v[2])}\n"
    a, b, c = names[key]
    return f"set atom {atom} {a} {fmt(v[0])} {b} {fmt(v[1])} {c} {fmt(v[2])}\n"


def shear_of(row):
    """The shear force F_s (on atom 1) from atom 2's force F_n n - F_s and the current normal."""
    xa = [row["v_x1"], row["v_y1"], row["v_z1"]]
    xb = [row["v_x2"], row["v_y2"], row["v_z2"]]
    n = unit([xb[i] - xa[i] for i in range(3)])
    fb = [row["c_fb[1]"], row["c_fb[2]"], row["c_fb[3]"]]
    return [row["c_fn"] * n[i] - fb[i] for i in range(3)], n


# ---------------------------------------------------------------- A. pulls
def reference(law, angle):
    out = subprocess.run([str(DEMBOND), "contact", "--dim", "3", "--law", law, "--angle", str(angle),
                          "--radius", repr(R), "--fracture-energy", repr(GF), "--steps", "200"],
                         check=True, capture_output=True, text=True).stdout
    lines = out.strip().splitlines()
    keys = lines[0].split(",")
    return [dict(zip(keys, l.split(","))) for l in lines[1:]]


def pulls(t, work):
    for law in LAWS:
        for angle in (0, 30, 60, 90):
            ref = reference(law, angle)
            du_n = increment(ref, "u_n_m")[0] if angle != 90 else 0.0
            du_s = increment(ref, "u_s_m")[0] if angle else 0.0
            v = [-du_n / 2 * c for c in E]
            w = [-du_s / (2 * R) * c for c in W]
            steps = len(ref) - 1
            s = head(law, "pull3.data") + vec_cmd(1, "v", [-c for c in v]) + vec_cmd(2, "v", v)
            s += vec_cmd("*", "omega", w) + "fix move all dembond/cd driven yes\n"
            s += OUTPUT.format(every=1) + f"run {steps}\n"
            rows = thermo(run_lammps(s, work, f"pull3_{law}_{angle}")[0])
            peak = max(abs(float(r["f_n_n"])) + abs(float(r["f_s_n"])) for r in ref)
            worst = {"F_n": 0.0, "F_s.s": 0.0, "F_s off s": 0.0, "torque": 0.0}
            for row in rows[1:]:
                r = ref[int(row["Step"])]
                fs, n = shear_of(row)
                fs_ref = float(r["f_s_n"])
                along = dot(fs, SD)
                off = math.sqrt(dot(cross(fs, SD), cross(fs, SD)))    # the part off s
                tq_ref = [R * c for c in cross(n, [fs_ref * c for c in SD])]
                tq = [row["c_tb[1]"], row["c_tb[2]"], row["c_tb[3]"]]
                worst["F_n"] = max(worst["F_n"], abs(row["c_fn"] - float(r["f_n_n"])) / peak)
                worst["F_s.s"] = max(worst["F_s.s"], abs(along - fs_ref) / peak)
                worst["F_s off s"] = max(worst["F_s off s"], off / peak)
                worst["torque"] = max(worst["torque"], max(abs(tq[i] - tq_ref[i]) for i in range(3)) / (R * peak))
            figures = ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
            t.check(len(rows) == steps + 1 and max(worst.values()) <= TOL,
                    f"3D pull {law} {angle:>2} deg ({steps} steps, peak {peak:.6g} N): max |d|/F_peak: {figures} (tol {TOL:g})")
            if law != "contact_bond":
                t.check(abs(rows[-1]["c_dmg"] - float(ref[-1]["damage"])) <= 1e-9,
                        f"3D pull {law} {angle:>2} deg: final damage {rows[-1]['c_dmg']:.9f} = explorer's {ref[-1]['damage']}")



# ---------------------------------------------------------------- B. turning shear
DU = 1e-8     # shear increment per step of stage 1 (elastic: S_s/K_s = 2.1e-6 m)
N1 = 20


def turn_script(axis, theta_step, steps, every):
    """Stage 1: a shear force along SD from spins; stage 2: the pair turned rigidly about `axis`
    through the origin (fix move rotate sets positions and spins), theta_step rad per step."""
    w = [-DU / (2 * R) * c for c in W]
    period = 2 * math.pi / theta_step
    return (head("contact_bond", "pull3.data") + vec_cmd("*", "omega", w)
            + "fix move all dembond/cd driven yes\n" + OUTPUT.format(every=N1) + f"run {N1}\n"
            + "unfix move\n" + f"fix rot all move rotate 0 0 0 {fmt(axis[0])} {fmt(axis[1])} "
            + f"{fmt(axis[2])} {fmt(period)}\nthermo {every}\nrun {steps}\n")


def turn_errors(rows, axis, theta_step):
    """The largest |F_s - Rot(theta) F_s0| and ||F_s| - |F_s0|| over stage 2, relative to |F_s0|,
    and the largest |F_n| / |F_s0|."""
    fs0, _ = shear_of([r for r in rows if r["Step"] == N1][0])
    mag0 = math.sqrt(dot(fs0, fs0))
    err = mag = fn = 0.0
    for row in rows:
        if row["Step"] <= N1:
            continue
        fs, _ = shear_of(row)
        exact = rotate(fs0, axis, theta_step * (row["Step"] - N1))
        err = max(err, math.sqrt(sum((fs[i] - exact[i]) ** 2 for i in range(3))) / mag0)
        mag = max(mag, abs(math.sqrt(dot(fs, fs)) - mag0) / mag0)
        fn = max(fn, abs(row["c_fn"]) / mag0)
    return err, mag, fn, mag0


def turning(t, work):
    for name, axis in (("about n x s (F_s in the plane of the turn)", W), ("about n (a twist)", E)):
        rows = thermo(run_lammps(turn_script(axis, 1e-3, 1000, 100), work, "turn_" + name.split()[1])[0])
        err, mag, fn, mag0 = turn_errors(rows, axis, 1e-3)
        t.check(err <= TOL and mag <= TOL and fn <= TOL,
                f"rigid turn by 1 rad {name}: |F_s - Rot F_s0| = {err:.1e}, ||F_s| - |F_s0|| = {mag:.1e}, "
                f"|F_n| = {fn:.1e} of |F_s0| = {mag0:.6g} N (tol {TOL:g})")
    general = unit([1.0, -2.0, 0.5])
    errs = []
    for theta, steps in ((1e-3, 1000), (1e-4, 10000)):
        rows = thermo(run_lammps(turn_script(general, theta, steps, steps // 10), work, f"turn_general_{steps}")[0])
        err, mag, fn, mag0 = turn_errors(rows, general, theta)
        errs.append(err)
        t.check(mag <= TOL and err <= 0.5 * theta * 1.0,
                f"rigid turn by 1 rad about (1,-2,0.5)/|.| in steps of {theta:g} rad: ||F_s| - |F_s0|| = {mag:.1e} "
                f"of |F_s0| (tol {TOL:g}), direction |F_s - Rot F_s0| = {err:.2e} (first order in the step: tol {0.5 * theta:g})")
    t.check(5 <= errs[0] / errs[1] <= 20,
            f"general turn: direction error {errs[0]:.2e} -> {errs[1]:.2e} for 10x smaller steps "
            f"(ratio {errs[0] / errs[1]:.2f}: first order)")


def turning_reference(law, angle):
    out = subprocess.run([str(DEMBOND), "contact", "--dim", "3", "--path", "turning", "--law", law,
                          "--angle", str(angle), "--radius", repr(R), "--fracture-energy", repr(GF),
                          "--steps", "200"], check=True, capture_output=True, text=True).stdout
    lines = out.strip().splitlines()
    keys = lines[0].split(",")
    return [dict(zip(keys, l.split(","))) for l in lines[1:]]


def turning_path(t, work):
    """The explorer's turning path (`dembond contact --dim 3 --path turning`: a preload at angle
    alpha, then a steady opening while the shear displacement turns on a circle): its frame
    (e_1, e_2, e_3) is (s, n x s, n) here. Each step's increments (differences of the printed
    path) are imposed by the atoms' velocities along n and their spins (omega = -(n x du_s)/(2R)),
    set before each step: the normal never turns, the shear displacement does."""
    for law in LAWS:
        ref = turning_reference(law, 30)
        s = head(law, "pull3.data") + "fix move all dembond/cd driven yes\n" + OUTPUT.format(every=1)
        s += "run 0\n"
        prev = [0.0, 0.0, 0.0]
        for r in ref[1:]:
            u = [float(r["u_n_m"]), float(r["u_s1_m"]), float(r["u_s2_m"])]
            du_n, d1, d2 = (u[i] - prev[i] for i in range(3))
            prev = u
            du_s = [d1 * SD[i] + d2 * W[i] for i in range(3)]
            w = [-c / (2 * R) for c in cross(E, du_s)]
            v = [-du_n / 2 * c for c in E]
            s += vec_cmd(1, "v", [-c for c in v]) + vec_cmd(2, "v", v) + vec_cmd("*", "omega", w)
            s += "run 1 pre no post no\n"
        rows = [r for r in thermo(run_lammps(s, work, f"turning_{law}")[0])]
        by_step = {int(r["Step"]): r for r in rows}
        peak = max(abs(float(r["f_n_n"])) + abs(float(r["f_s_n"])) for r in ref)
        worst = 0.0
        for r in ref[1:]:
            row = by_step[int(r["step"])]
            fs, _ = shear_of(row)
            got = [row["c_fn"], dot(fs, SD), dot(fs, W), dot(fs, E)]
            want = [float(r["f_n_n"]), float(r["f_s1_n"]), float(r["f_s2_n"]), 0.0]
            worst = max(worst, max(abs(got[i] - want[i]) for i in range(4)) / peak)
        turned = math.degrees(math.atan2(float(ref[-1]["u_s2_m"]), float(ref[-1]["u_s1_m"])))
        t.check(len(by_step) >= len(ref) and worst <= TOL,
                f"explorer's turning path, {law} 30 deg ({len(ref) - 1} steps, the shear displacement turned by "
                f"{turned:.1f} deg, final damage {float(ref[-1]['damage']):.4f}): F_n, F_s (both components, none "
                f"along n) within {worst:.1e} of the peak (tol {TOL:g})")


# A driven pair translating and spinning in all directions (dt = 1 s): every term of the kinematics.
VA, VB = [-3e-9, 1e-9, -2e-9], [4e-9, -2e-9, 5e-9]
WA, WB = [6e-7, -1e-6, 1.6e-6], [-1.2e-6, 4e-7, 8e-7]
REPLAY_STEPS = 300


def arm_turn(n0, phi):
    t2 = dot(phi, phi)
    if t2 < 1e-8:
        s1, s2 = 1.0 - t2 / 6.0, 0.5 - t2 / 24.0
    else:
        th = math.sqrt(t2)
        h = math.sin(0.5 * th)
        s1, s2 = math.sin(th) / th, 2.0 * h * h / t2
    c1 = cross(phi, n0)
    c2 = cross(phi, c1)
    return [s1 * c1[k] + s2 * c2[k] for k in range(3)]


def replay():
    """The plugin's kinematics (dembond_kinematics.h, BondDembond::turn_shear) over libdembond by
    ctypes: per step F_n and the force on atom 2."""
    L = DC.lib()
    L.dembond_bond_project_shear.restype = C.c_int32
    L.dembond_bond_project_shear.argtypes = [C.POINTER(DC.LawParams), C.POINTER(C.c_double), C.POINTER(C.c_double)]
    xa, xb = [-R * c for c in E], [R * c for c in E]
    d0 = [xb[k] - xa[k] for k in range(3)]
    law = DC.LAWS["exponential_softening"]
    bond = DC.Bond(law, KN, KS, S, S, 0.5, GF, R, R, area_kind=DC.AREA_SPHERE, dim=3)
    bond.geometry.overlap = R + R - math.sqrt(d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2])
    DC._check(L.dembond_bond_create(C.byref(bond.params), C.byref(bond.geometry), bond.state), "create")
    fs_slot = DC.SLOTS["force_shear"]
    out = []
    for _ in range(REPLAY_STEPS):
        xa = [xa[k] + VA[k] * 1.0 for k in range(3)]
        xb = [xb[k] + VB[k] * 1.0 for k in range(3)]
        d = [xb[k] - xa[k] for k in range(3)]
        ln, ln0 = math.sqrt(dot(d, d)), math.sqrt(dot(d0, d0))
        inv, inv0 = 1.0 / ln, 1.0 / ln0
        n0 = [d0[k] * inv0 for k in range(3)]
        n = [d[k] * inv for k in range(3)]
        du_n = -(ln - ln0)
        pa, pb = [w * 1.0 for w in WA], [w * 1.0 for w in WB]
        ta, tb = arm_turn(n0, pa), arm_turn(n0, pb)
        ds = [(d[k] - d0[k]) - R * ta[k] - R * tb[k] for k in range(3)]
        dn = dot(ds, n)
        du_s = (C.c_double * 3)(*[ds[k] - dn * n[k] for k in range(3)])
        beta = 0.5 * (dot(pa, n) + dot(pb, n))
        DC._check(L.dembond_bond_project_shear(C.byref(bond.params), bond.state, (C.c_double * 3)(*n)), "project")
        f = [bond.state[fs_slot + k] for k in range(3)]
        if beta != 0.0 and dot(f, f) != 0.0:
            nf = cross(n, f)
            g = [math.cos(beta) * f[k] + math.sin(beta) * nf[k] for k in range(3)]
            m = cross(n, g)
            if dot(m, m) > 0.25 * dot(g, g):
                DC._check(L.dembond_bond_project_shear(C.byref(bond.params), bond.state,
                                                       (C.c_double * 3)(*m)), "twist")
        DC._check(L.dembond_bond_update_3d(C.byref(bond.params), bond.state, du_n, du_s, None), "update")
        d0 = d
        fn = bond.state[DC.SLOTS["force_normal"]]
        out.append((fn, [fn * n[k] - bond.state[fs_slot + k] for k in range(3)], bond.state[DC.SLOTS["damage"]]))
    return out


def spins_replay(t, work):
    s = head("exponential_softening", "pull3.data")
    s += vec_cmd(1, "v", VA) + vec_cmd(2, "v", VB) + vec_cmd(1, "omega", WA) + vec_cmd(2, "omega", WB)
    s += "fix move all dembond/cd driven yes\n" + OUTPUT.format(every=1) + f"run {REPLAY_STEPS}\n"
    rows = thermo(run_lammps(s, work, "spins_replay")[0])
    ref = replay()
    peak = max(abs(fn) + math.sqrt(dot(fb, fb)) for fn, fb, _ in ref)
    worst, same = 0.0, True
    for row in rows[1:]:
        fn, fb, _ = ref[int(row["Step"]) - 1]
        got = [row["c_fb[1]"], row["c_fb[2]"], row["c_fb[3]"]]
        worst = max(worst, abs(row["c_fn"] - fn) / peak, max(abs(got[k] - fb[k]) for k in range(3)) / peak)
        same = same and row["c_fn"] == fn and got == fb
    damage = ref[-1][2]
    t.check(len(rows) == REPLAY_STEPS + 1 and worst <= 1e-12 and damage > 0.5,
            f"translating and spinning pair (spins with twist, {REPLAY_STEPS} steps, exponential, final damage "
            f"{damage:.4f}) vs the ctypes replay: max |dF|/F_peak = {worst:.1e} (tol 1e-12; identical to the bit: {same})")


def refused(t, work, name, script, expect):
    """The run must stop with an error that contains `expect`."""
    try:
        run_lammps(script, work, name)
        msg = "the run did not stop"
    except RuntimeError as e:
        msg = str(e)
    line = next((l.strip() for l in msg.splitlines() if l.startswith("ERROR")), msg[:300])
    t.check(expect in msg, f"refused: {line}")


def refusals(t, work):
    jump = 0.6 * 2 * R
    s = head("contact_bond", "pull3.data") + "group b id 2\nrun 0\n"
    s += "displace_atoms b move {} {} {} units box\nrun 0\n".format(*[fmt(jump * c) for c in SD])
    refused(t, work, "refuse_jump", s, "more than half the bond's length")
    s = head("contact_bond", "pull3.data") + "fix cd all dembond/cd inertia disk\nrun 0\n"
    refused(t, work, "refuse_disk", s, "inertia disk is for 2D")


# ---------------------------------------------------------------- D. 1 vs 2 ranks
RB, KB, SIGB = 1e-3, 5e7, 2e6
MB = 2400 * 4 / 3 * math.pi * RB ** 3
DTB = 0.1 * math.sqrt(MB / KB)
STEPS_B = 3000


def block_data(work):
    """The FCC block bonded by create_bonds on one rank, written to a data file (create_bonds
    orders each atom's bonds by the neighbour list, which depends on the decomposition)."""
    a = 2 * math.sqrt(2) * RB    # FCC: nearest neighbours at 2R
    s = f"""units si
dimension 3
boundary f f f
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {fmt(6 * RB)}
lattice fcc {fmt(a)}
region box block -1 7 -1 4 -1 4
create_box 3 box bond/types 1 extra/bond/per/atom 12 extra/special/per/atom 60
region blk block 0 5 0 2 0 2
create_atoms 1 region blk
set type 1 diameter {fmt(2 * RB)}
set type 1 density 2400
region lg block INF {fmt(0.6 * a)} INF INF INF INF units box
region rg block {fmt(4.4 * a)} INF INF INF INF INF units box
set region lg type 2
set region rg type 3
pair_style zero {fmt(3 * RB)}
pair_coeff * *
bond_style zero
bond_coeff *
special_bonds lj 0 1 1 coul 0 1 1
create_bonds many all all 1 0.0 {fmt(2.0001 * RB)}
write_data block.data nocoeff
"""
    run_lammps(s, work, "block_data")


def block_script(procs, integrator):
    return f"""units si
dimension 3
boundary f f f
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {fmt(6 * RB)}
processors {procs}
special_bonds lj 0 1 1 coul 1 1 1
plugin load {PLUGIN}
read_data ../block.data
pair_style zero {fmt(3 * RB)}
pair_coeff * *
bond_style dembond
bond_coeff 1 exponential_softening kn {KB!r} ks {KB / 2!r} tensile {SIGB!r} shear {SIGB!r} friction 0.5 gf 50 strength stress
neigh_modify every 1 delay 0 check no
group free type 1
group left type 2
group right type 3
group grips type 2 3
velocity left set -0.03 0 0
velocity right set 0.03 0.012 -0.009
timestep {fmt(DTB)}
fix grip grips dembond/cd driven yes
fix free free {integrator}
compute db all dembond/bonds
thermo_style custom step c_db[1] c_db[2] c_db[3]
thermo_modify format float %.17g
thermo 1000
run {STEPS_B}
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"""


def ranks(t, work):
    block_data(work)
    for name, integrator in (("fix nve/sphere", "nve/sphere"), ("fix dembond/cd", "dembond/cd damping 0.7")):
        finals, rows = [], []
        for n, procs in ((1, "1 1 1"), (2, "2 1 1")):
            sub = work / f"block_{integrator.split()[0].replace('/', '_')}_{n}"
            log, _ = run_lammps(block_script(procs, integrator), sub, "block", ranks=n)
            finals.append((sub / "final.dump").read_text().split("ITEM: ATOMS")[1])
            rows.append(thermo(log)[-1])
        atoms = [l.split() for l in finals[0].strip().splitlines()[1:]]
        spin = max(abs(float(v)) for a in atoms for v in a[7:10])
        t.check(finals[0] == finals[1] and rows[0]["c_db[3]"] > 0 and spin > 0,
                f"3D FCC block ({len(atoms)} spheres, {int(rows[0]['c_db[1]'])} bonds, {STEPS_B} steps, {name}): "
                f"{int(rows[0]['c_db[3]'])} softened / {int(rows[0]['c_db[2]'])} broken, max |omega| {spin:.3g} rad/s; "
                f"1 vs 2 ranks: final positions, velocities and spins identical to the bit: {finals[0] == finals[1]}")


# ---------------------------------------------------------------- C. motion velocities do not carry
DELTA = 1e-7


def between_runs(t, work):
    (work / "pull2.data").write_text(pair_data([-R, 0.0, 0.0], [R, 0.0, 0.0], dim=2))
    s = head("contact_bond", "pull2.data", dim=2, coeff=COEFF + " thickness 1.0") + OUTPUT.format(every=1)
    s += f"run 0\ndisplace_atoms b move {fmt(DELTA)} 0 0 units box\nrun 0\n"
    rows = thermo(run_lammps(s, work, "displace_2d")[0])
    rel = abs(rows[-1]["c_fn"] + KN * DELTA) / (KN * DELTA)
    t.check(rows[0]["c_fn"] == 0.0 and rel <= TOL,
            f"2D displace_atoms by 100 nm along the bond: F_n = {rows[-1]['c_fn']:.10g} N = -K_n 1e-7 m to {rel:.1e} (tol {TOL:g})")

    s = head("contact_bond", "pull3.data") + OUTPUT.format(every=1) + "run 0\n"
    s += "displace_atoms b move {} {} {} units box\nrun 0\n".format(*[fmt(DELTA * c) for c in E])
    s += "displace_atoms b move {} {} {} units box\nrun 0\n".format(*[fmt(-DELTA * c) for c in E])
    s += "displace_atoms b move {} {} {} units box\nrun 0\n".format(*[fmt(DELTA * c) for c in SD])
    rows = thermo(run_lammps(s, work, "displace_3d")[0])
    rel = abs(rows[1]["c_fn"] + KN * DELTA) / (KN * DELTA)
    t.check(rel <= TOL, f"3D displace_atoms by 100 nm along the bond: F_n = {rows[1]['c_fn']:.10g} N = -K_n 1e-7 m to {rel:.1e} (tol {TOL:g})")
    back = abs(rows[2]["c_fn"]) / (KN * DELTA)
    t.check(back <= TOL, f"3D displace_atoms back: F_n = {rows[2]['c_fn']:.3g} N ({back:.1e} of K_n 1e-7 m)")
    fs, n = shear_of(rows[3])
    along = dot(fs, SD)
    rel = abs(along - KS * DELTA) / (KS * DELTA)
    geo = -KN * (2 * R * math.sqrt(1 + (DELTA / (2 * R)) ** 2) - 2 * R)    # the bond lengthens by delta^2/(2L)
    t.check(rel <= TOL and abs(rows[3]["c_fn"] - geo) <= 1e-4 * abs(geo),
            f"3D displace_atoms by 100 nm across the bond: F_s.s = {along:.10g} N = K_s 1e-7 m to {rel:.1e} (tol {TOL:g}); "
            f"F_n = {rows[3]['c_fn']:.6g} N = -K_n (sqrt(L^2 + delta^2) - L) = {geo:.6g} N")

    scale = " ".join(f"{a} scale 1.00001" for a in "xyz")
    s = head("contact_bond", "pull3.data") + OUTPUT.format(every=1) + f"run 0\nchange_box all {scale} remap\nrun 0\n"
    rows = thermo(run_lammps(s, work, "change_box")[0])
    rel = abs(rows[-1]["c_fn"] + KN * 1e-5 * 2 * R) / (KN * 1e-5 * 2 * R)
    t.check(rel <= TOL, f"change_box {scale} remap: F_n = {rows[-1]['c_fn']:.10g} N = -K_n 1e-5 L to {rel:.1e} (tol {TOL:g})")

    # the box grows at each step's end (remap x): the force at step k sees k - 1 of the 10 steps
    s = head("contact_bond", "pull3.data") + OUTPUT.format(every=5)
    s += f"fix def all deform 1 {scale} remap x\nrun 10\nunfix def\nrun 0\n"
    rows = thermo(run_lammps(s, work, "fix_deform")[0])
    mid = [r for r in rows if r["Step"] == 5][0]["c_fn"] / (-KN * 1e-5 * 2 * R)
    rel = abs(rows[-1]["c_fn"] + KN * 1e-5 * 2 * R) / (KN * 1e-5 * 2 * R)
    t.check(rel <= TOL and abs(mid - 0.4) <= 1e-6,
            f"fix deform {scale} remap x over 10 steps: F_n at step 5 = {mid:.9f} of -K_n 1e-5 L (0.4), "
            f"after the run {rows[-1]['c_fn']:.10g} N = -K_n 1e-5 L to {rel:.1e} (tol {TOL:g})")

if __name__ == "__main__":
    require_host()
    T = Tally()
    WORK = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-3d")
    PARTS = sys.argv[2] if len(sys.argv) > 2 else "ABCD"    # a subset while developing
    WORK.mkdir(parents=True, exist_ok=True)
    (WORK / "pull3.data").write_text(pair_data([-R * c for c in E], [R * c for c in E]))
    if "A" in PARTS:
        pulls(T, WORK)
    if "B" in PARTS:
        turning(T, WORK)
        turning_path(T, WORK)
        spins_replay(T, WORK)
    if "C" in PARTS:
        between_runs(T, WORK)
        refusals(T, WORK)
    if "D" in PARTS:
        ranks(T, WORK)
    T.finish()
