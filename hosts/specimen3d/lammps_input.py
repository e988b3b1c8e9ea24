#!/usr/bin/env python3
"""The 3D tension specimen as a LAMMPS run with bond_style dembond (issue 34).

  python3 hosts/specimen3d/lammps_input.py OUTDIR [--specimen TXT] [--max-strain E]
          [--damping local|viscous] [--gamma G]
      writes OUTDIR/specimen3d.data and OUTDIR/in.tension3d
  cd OUTDIR && $LMP -var PLUGIN $PLUGIN -in in.tension3d     (after hosts/lammps/env.sh; 1 rank
      or $MPIRUN -n 2 ...)
  python3 hosts/specimen3d/lammps_input.py --csv OUTDIR OUT.csv [--specimen TXT] [--damping ...]
      turns the run's series into the CSV columns compare.py reads (those of yade_cpm.csv)

The protocol is specimen.toml's (README.md), as in hosts/yade/tension3d.py: grips driven at -v/2
and +v/2 along x (fix dembond/cd driven yes), no gravity, the same time step and output period.
Damping, `local` (the protocol): fix dembond/cd damping 0.7, the rule of YADE's NewtonIntegrator;
`viscous`: fix nve/sphere + fix viscous G on the free particles (F = -G v, translations only),
the damping that LIGGGHTS also has (liggghts_input.py), for the LAMMPS-LIGGGHTS comparison.
G defaults to viscous_gamma(sp): relaxation time m_mean/G = 100 dt.
"""
import argparse
import sys
from pathlib import Path

sys.dont_write_bytecode = True
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from specimen import Specimen  # noqa: E402

SERIES_TITLE = "# step strain stress_pa force_n elastic_unload_j dissipated_bonds_j kinetic_j damping_j softened broken"


def fmt(x):
    return repr(float(x))


def viscous_gamma(sp):
    """G (N s/m) of the viscous comparison: the mean particle's velocity relaxes in 100 steps
    (m_mean / G = 100 dt), about 12 us, near critical damping of the specimen's slowest axial
    mode (period about 2 L / c, some 50-100 us) and 1e3 times the time to the peak."""
    m_mean = sum(sp.mass(k) for k in range(len(sp.p))) / len(sp.p)
    return m_mean / (100.0 * sp.dt)


def write_data(sp, path):
    """Atom types: 1 free, 2 left grip, 3 right grip; bond type 1. read_data computes each mass
    from the density column as rho * 4/3 pi r^3 in 3D, the specimen's own masses."""
    margin = 10 * sp.r_max
    left, right = set(sp.left), set(sp.right)
    out = ["dembond 3D tension specimen (hosts/specimen3d)", "",
           f"{len(sp.p)} atoms", f"{len(sp.b)} bonds", "3 atom types", "1 bond types", "",
           f"{-margin!r} {sp.length + margin!r} xlo xhi",
           f"{-margin!r} {sp.width + margin!r} ylo yhi",
           f"{-margin!r} {sp.height + margin!r} zlo zhi", "", "Atoms # bpm/sphere", ""]
    for k, (x, y, z, r) in enumerate(sp.p):
        typ = 2 if k in left else (3 if k in right else 1)
        out.append(f"{k + 1} 1 {typ} {2.0 * r!r} {sp.rho!r} {x!r} {y!r} {z!r}")
    out += ["", "Bonds", ""]
    out += [f"{n + 1} 1 {i + 1} {j + 1}" for n, (i, j) in enumerate(sp.b)]
    Path(path).write_text("\n".join(out) + "\n")


def script(sp, steps, damping, gamma):
    half = 0.5 * sp.speed
    every = sp.output_every
    if damping == "local":
        integ = f"fix cd free dembond/cd damping {fmt(sp.damping)} inertia sphere\n"
        ed = "f_cd"
    else:
        integ = f"fix cd free nve/sphere\nfix visc free viscous {fmt(gamma)}\n"
        ed = "0"  # integrated from every step's power G sum v^2 (to_csv)
    return f"""# 3D tension specimen, hosts/specimen3d, damping {damping}
units si
dimension 3
boundary f f f
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {fmt(4 * sp.r_max)}
special_bonds lj 0 1 1 coul 1 1 1
plugin load ${{PLUGIN}}
read_data specimen3d.data
bond_style dembond break no
bond_coeff 1 exponential_softening kn {fmt(sp.kn)} ks {fmt(sp.ks)} tensile {fmt(sp.sigma_t)} shear {fmt(sp.sigma_s)} friction {fmt(sp.friction)} gf {fmt(sp.gf)} strength stress area_kind sphere
group free type 1
group left type 2
group right type 3
group grips type 2 3
velocity left set {fmt(-half)} 0 0
velocity right set {fmt(half)} 0 0
timestep {fmt(sp.dt)}
neighbor {fmt(sp.r_max)} bin
{integ}fix grip grips dembond/cd driven yes
compute fl left reduce sum fx
compute fr right reduce sum fx
compute db all dembond/bonds
compute kef free ke
compute erf free erotate/sphere
variable vsq atom vx*vx+vy*vy+vz*vz
compute vsq free reduce sum v_vsq
variable F equal 0.5*(c_fl-c_fr)
variable strain equal step*{fmt(sp.speed * sp.dt / sp.gauge)}
variable stress equal v_F/{fmt(sp.section)}
thermo_style custom step v_strain v_stress c_db[4] c_db[5] c_db[2] cpu
thermo_modify format float %.10g norm no
thermo {every * 20}
fix series all print 1 "$(step) $(v_F:%.17g) $(c_vsq:%.17g)" file force_every_step.txt screen no
fix out all print {every} "$(step) $(v_strain:%.10g) $(v_stress:%.10g) $(v_F:%.10g) $(c_db[4]:%.10g) $(c_db[5]:%.10g) $(c_kef+c_erf:%.10g) $({ed}:%.10g) $(c_db[3]) $(c_db[2])" file series.txt screen no title "{SERIES_TITLE}"
run {steps}
"""


def read_columns(path):
    rows = []
    for line in Path(path).read_text().splitlines():
        s = line.split()
        if s and not s[0].startswith("#"):
            rows.append(s)
    return rows


def integrals(per_step, dt, speed, gamma):
    """{step: W} and {step: W_viscous} by the trapezoid rule over every step's grip force F and
    sum v^2 (W = integral F v dt, v the grips' relative speed; W_viscous = integral G sum v^2 dt)."""
    if int(per_step[0][0]) != 0:   # LIGGGHTS' fix print starts at step 1: nothing acts at step 0
        per_step = [["0", "0", "0"]] + per_step
    steps = [int(r[0]) for r in per_step]
    f = [float(r[1]) for r in per_step]
    p = [gamma * float(r[2]) for r in per_step]
    w, wv, w_at, wv_at = 0.0, 0.0, {steps[0]: 0.0}, {steps[0]: 0.0}
    for a in range(1, len(steps)):
        h = (steps[a] - steps[a - 1]) * dt
        w += 0.5 * (f[a] + f[a - 1]) * speed * h
        wv += 0.5 * (p[a] + p[a - 1]) * h
        w_at[steps[a]], wv_at[steps[a]] = w, wv
    return w_at, wv_at


CSV_COLS = ("step time_s strain stress_pa force_n work_j elastic_unload_j kinetic_j damping_j "
            "dissipated_bonds_j dissipated_unload_j softened broken").split()


def write_csv(out, rows):
    with open(out, "w") as fh:
        fh.write(",".join(CSV_COLS) + "\n")
        for r in rows:
            fh.write(",".join("%d" % v if isinstance(v, int) else "%.10g" % v for v in r) + "\n")
    print(f"wrote {out} ({len(rows)} rows)")


def to_csv(outdir, out, sp, damping, gamma):
    """series.txt + force_every_step.txt -> the CSV of yade_cpm.csv's columns."""
    outdir = Path(outdir)
    w_at, wv_at = integrals(read_columns(outdir / "force_every_step.txt"), sp.dt, sp.speed,
                            gamma if damping == "viscous" else 0.0)
    rows = []
    for s in read_columns(outdir / "series.txt"):
        k = int(s[0])
        strain, stress, f, u, g, ek, ed = map(float, s[1:8])
        if damping == "viscous":
            ed = wv_at[k]
        w = w_at.get(k, float("nan"))
        rows.append([k, k * sp.dt, strain, stress, f, w, u, ek, ed, g, w - u - ek - ed,
                     int(float(s[8])), int(float(s[9]))])
    write_csv(out, rows)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--csv", nargs=2, metavar=("OUTDIR", "OUT_CSV"))
    ap.add_argument("outdir", nargs="?")
    ap.add_argument("--specimen", default=str(HERE / "specimen.txt"))
    ap.add_argument("--max-strain", type=float)
    ap.add_argument("--damping", choices=("local", "viscous"), default="local")
    ap.add_argument("--gamma", type=float)
    a = ap.parse_args(argv)
    sp = Specimen(a.specimen)
    gamma = a.gamma if a.gamma is not None else viscous_gamma(sp)
    if a.csv:
        to_csv(a.csv[0], a.csv[1], sp, a.damping, gamma)
        return
    if a.max_strain:
        sp.max_strain = a.max_strain
    steps = int(-(-sp.max_strain * sp.gauge // (sp.speed * sp.dt)))
    out = Path(a.outdir)
    out.mkdir(parents=True, exist_ok=True)
    write_data(sp, out / "specimen3d.data")
    (out / "in.tension3d").write_text(script(sp, steps, a.damping, gamma))
    print(sp.summary())
    print(f"damping {a.damping}" + (f", G = {gamma:.6g} N s/m" if a.damping == "viscous" else ""))
    print(f"wrote {out}/specimen3d.data and {out}/in.tension3d ({steps} steps); run: "
          f"cd {out} && $LMP -var PLUGIN $PLUGIN -in in.tension3d")


if __name__ == "__main__":
    main(sys.argv[1:])
