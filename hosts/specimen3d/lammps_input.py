#!/usr/bin/env python3
"""The 3D tension specimen as a LAMMPS run with bond_style dembond (issue 34).

  python3 hosts/specimen3d/lammps_input.py OUTDIR [SPECIMEN.txt] [MAX_STRAIN]
      writes OUTDIR/specimen3d.data and OUTDIR/in.tension3d
  cd OUTDIR && $LMP -in in.tension3d          (after hosts/lammps/env.sh; one rank or mpirun -n N)
  python3 hosts/specimen3d/lammps_input.py --csv OUTDIR/series.txt OUT.csv [SPECIMEN.txt]
      turns the run's series into the CSV columns compare.py reads (those of yade_cpm.csv)

The input assumes the 3D plugin (branch i34-lammps3d): bond_style dembond and fix dembond/cd
with `dimension 3`, the 2D syntax of docs/hosts/bond_dembond.md and fix_dembond_cd.md otherwise,
`area_kind sphere` (A = pi Rbar^2) and `inertia sphere`. Until that plugin lands it stops at
init_style ("2D only"). The protocol is specimen.toml's, as in hosts/yade/tension3d.py.
"""
import sys
from pathlib import Path

sys.dont_write_bytecode = True
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from specimen import Specimen  # noqa: E402

REPO = HERE.parent.parent
PLUGIN_DEFAULT = "${PLUGIN}"  # set by `-var PLUGIN /path/libdembond_lammps.so` on the command line


def fmt(x):
    return repr(float(x))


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


def script(sp, steps):
    half = 0.5 * sp.speed
    every = sp.output_every
    return f"""# 3D tension specimen, hosts/specimen3d (needs the 3D dembond plugin)
units si
dimension 3
boundary f f f
atom_style bpm/sphere
newton on off
comm_modify vel yes cutoff {fmt(4 * sp.r_max)}
special_bonds lj 0 1 1 coul 1 1 1
plugin load {PLUGIN_DEFAULT}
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
fix cd free dembond/cd damping {fmt(sp.damping)} inertia sphere
fix grip grips dembond/cd driven yes
compute fl left reduce sum fx
compute fr right reduce sum fx
compute db all dembond/bonds
compute kef free ke
compute erf free erotate/sphere
variable F equal 0.5*(c_fl-c_fr)
variable strain equal step*{fmt(sp.speed * sp.dt / sp.gauge)}
variable stress equal v_F/{fmt(sp.section)}
thermo_style custom step v_strain v_stress c_db[4] c_db[5] c_db[2] f_cd
thermo_modify format float %.10g norm no
thermo {every * 20}
fix series all print 1 "$(step) $(v_F:%.17g)" file force_every_step.txt screen no
fix out all print {every} "$(step) $(v_strain:%.10g) $(v_stress:%.10g) $(v_F:%.10g) $(c_db[4]:%.10g) $(c_db[5]:%.10g) $(c_kef+c_erf:%.10g) $(f_cd:%.10g) $(c_db[3]) $(c_db[2])" file series.txt screen no title "# step strain stress_pa force_n elastic_unload_j dissipated_bonds_j kinetic_j damping_j softened broken"
run {steps}
"""


def to_csv(series, out, dt, speed):
    """Series + force_every_step.txt -> the CSV of yade_cpm.csv's columns (work by the trapezoid
    rule on every step's grip force)."""
    series = Path(series)
    forces = {}
    for line in (series.parent / "force_every_step.txt").read_text().splitlines():
        s = line.split()
        if len(s) == 2 and not s[0].startswith("#"):
            forces[int(s[0])] = float(s[1])
    steps = sorted(forces)
    work, w_at = 0.0, {steps[0]: 0.0}
    for a, b in zip(steps, steps[1:]):
        work += 0.5 * (forces[a] + forces[b]) * speed * dt * (b - a)
        w_at[b] = work
    cols = ("step time_s strain stress_pa force_n work_j elastic_unload_j kinetic_j damping_j "
            "dissipated_bonds_j dissipated_unload_j softened broken").split()
    rows = []
    for line in series.read_text().splitlines():
        s = line.split()
        if not s or s[0].startswith("#"):
            continue
        k = int(s[0])
        strain, stress, f, u, g, ek, ed = map(float, s[1:8])
        w = w_at.get(k, float("nan"))
        rows.append([k, k * dt, strain, stress, f, w, u, ek, ed, g, w - u - ek - ed, int(float(s[8])),
                     int(float(s[9]))])
    with open(out, "w") as fh:
        fh.write(",".join(cols) + "\n")
        for r in rows:
            fh.write(",".join("%d" % v if isinstance(v, int) else "%.10g" % v for v in r) + "\n")
    print(f"wrote {out} ({len(rows)} rows)")


def main(argv):
    if argv and argv[0] == "--csv":
        sp = Specimen(argv[3]) if len(argv) > 3 else Specimen()
        to_csv(argv[1], argv[2], sp.dt, sp.speed)
        return
    out = Path(argv[0])
    sp = Specimen(argv[1]) if len(argv) > 1 else Specimen()
    if len(argv) > 2:
        sp.max_strain = float(argv[2])
    steps = int(-(-sp.max_strain * sp.gauge // (sp.speed * sp.dt)))
    out.mkdir(parents=True, exist_ok=True)
    write_data(sp, out / "specimen3d.data")
    (out / "in.tension3d").write_text(script(sp, steps))
    print(sp.summary())
    print(f"wrote {out}/specimen3d.data and {out}/in.tension3d ({steps} steps); run: "
          f"cd {out} && $LMP -var PLUGIN $PLUGIN -in in.tension3d")


if __name__ == "__main__":
    main(sys.argv[1:])
