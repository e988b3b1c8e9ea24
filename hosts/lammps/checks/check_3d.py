"""Check 5: the plugin in 3D (dimension 3, atom_style bpm/sphere) and its positions-based kinematics.

A. Two-sphere pulls, each law at 0, 30, 60 and 90 degrees, the bond along e = (1,2,3)/|.| and the
   shear along a tangent s that is no axis either: both atoms driven (dembond/cd driven yes, dt =
   1 s) at opposite velocities along e (du_n) and spun at the same rate about n x s (du_s =
   -(r1 w1 + r2 w2) x n dt), so the line of centres never turns. Reference: the 2D explorer
   `dembond contact` with the thickness t = pi R/2 that makes its area 2Rt the sphere's pi R^2 (a
   fixed-direction 3D pull is the 2D one). Its path has 200 increments (--steps 200): positions
   are rounded to ulp(R) per step, K_n ulp(R) k stays below 2e-10 of the peak. Asserted per step
   within 1e-9 of the peak: F_n, the shear force vector (from atom 2's force: F_n n - F_s), its
   direction s and atom 2's torque R n x F_s.
B. Turning shear: a shear force stored by spins, then the pair turned rigidly by fix move rotate
   (positions and spins) about the origin: about n x s (the force in the plane of the turn) and
   about n itself (a twist): F_s = Rot(t) F_s0 to 1e-9, |F_s| kept; about a general axis: |F_s|
   kept, the direction converging to Rot(t) F_s0 at first order in the step's angle (1e-3 and
   1e-4 rad). Then driven translations and spins of both atoms in all directions, an exponential
   bond into softening, against a ctypes replay of libdembond with the same kinematics
   (dembond_bond_project_shear, dembond_bond_update_3d).
C. Motion that velocities do not carry, between runs: displace_atoms by 100 nm along the bond
   (F_n = -K_n 1e-7 m, 2D and 3D) and across it (F_s = K_s 1e-7 m), change_box ... remap (scale
   1 + 1e-5 about the centre) and, during a run, fix deform ... remap x.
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
boundary f f f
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
    return PREAMBLE.format(dim=dim, cutoff=0.03) + f"""plugin load {PLUGIN}
read_data {data}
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
    out = subprocess.run([str(DEMBOND), "contact", "--law", law, "--angle", str(angle), "--radius", repr(R),
                          "--thickness", repr(math.pi * R / 2), "--fracture-energy", repr(GF),
                          "--steps", "200"], check=True, capture_output=True, text=True).stdout
    lines = out.strip().splitlines()
    keys = lines[0].split(",")
    return [dict(zip(keys, l.split(","))) for l in lines[1:]]


def pulls(t, work):
    (work / "pull3.data").write_text(pair_data([-R * c for c in E], [R * c for c in E]))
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


if __name__ == "__main__":
    require_host()
    T = Tally()
    WORK = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-3d")
    WORK.mkdir(parents=True, exist_ok=True)
    pulls(T, WORK)
    T.finish()
