#!/usr/bin/env python3
"""The 3D tension specimen as a LIGGGHTS run with the dembond cohesion model (issue 34).

  python3 hosts/specimen3d/liggghts_input.py OUTDIR [--specimen TXT] [--max-strain E]
          [--damping viscous|none] [--gamma G]
      writes OUTDIR/specimen3d.data and OUTDIR/in.tension3d
  cd OUTDIR && LD_PRELOAD=$PLUGIN $LIGGGHTS -in in.tension3d      (after hosts/liggghts/env.sh)
  python3 hosts/specimen3d/liggghts_input.py --csv OUTDIR OUT.csv [--specimen TXT] [--damping ...]
      the run's series and bond dumps -> the CSV columns of lammps_input.py / yade_cpm.csv

The protocol of specimen.toml (README.md) with two differences that LIGGGHTS imposes:
- Bonds: LIGGGHTS has no bond list; `cohesion dembond bond_gap_length h` bonds, at the first
  force computation, every pair with r - r_i - r_j <= h, h the file's gap (its header), which
  makes the file's bonds (the count is checked in the CSV step against the file's). Pairs that
  touch later (and broken bonds) are Hooke contacts of pair gran (youngsModulus 1e8 Pa, the
  compaction's, mu 0.5); LAMMPS has none (no pair style) and keeps broken bonds as the law's
  frictional contact.
- Damping: LIGGGHTS 3.8 has no local non-viscous damping (fix dembond/cd's and YADE's rule), so
  the free particles are integrated by fix nve/sphere with fix viscous G (F = -G v, translations
  only; lammps_input.py --damping viscous is the same), or undamped. Grips: fix move linear.
The stored energy U, G_micro and the damaged/broken counts are read from the bonds' states
(contact history, compute pair/gran/local ... history), dumped every output step.
"""
import argparse
import math
import re
import sys
from pathlib import Path

sys.dont_write_bytecode = True
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from specimen import Specimen  # noqa: E402
from lammps_input import fmt, integrals, read_columns, viscous_gamma, write_csv  # noqa: E402

REACH = 0.2        # bond_reach: pairs up to 1.2 (r_i + r_j) apart reach the model; a bond breaks
                   # (1e-6 S left) some 0.14 mm = 0.05 (r_i + r_j) open
HISTORY = 17       # the model's contact-history values: the state block (16) and a flag


def bond_gap_length(path, sp):
    """The file's bond gap h (m), from its header line `... gap d - r_i - r_j <= H m`."""
    m = re.search(r"<=\s*([0-9.eE+-]+)\s*m", Path(path).read_text()[:2000])
    if m:
        return float(m.group(1))
    return sp.cfg["geometry"]["bond_gap_factor"] * sp.cfg["geometry"]["r_min_m"]


def write_data(sp, path):
    """atom_style granular: id type diameter density x y z; types 1 free, 2 left, 3 right."""
    margin = 10 * sp.r_max
    left, right = set(sp.left), set(sp.right)
    out = ["dembond 3D tension specimen (hosts/specimen3d)", "", f"{len(sp.p)} atoms", "3 atom types", "",
           f"{-margin!r} {sp.length + margin!r} xlo xhi",
           f"{-margin!r} {sp.width + margin!r} ylo yhi",
           f"{-margin!r} {sp.height + margin!r} zlo zhi", "", "Atoms", ""]
    for k, (x, y, z, r) in enumerate(sp.p):
        typ = 2 if k in left else (3 if k in right else 1)
        out.append(f"{k + 1} {typ} {2.0 * r!r} {sp.rho!r} {x!r} {y!r} {z!r}")
    Path(path).write_text("\n".join(out) + "\n")


def script(sp, steps, gap, damping, gamma):
    half, every = 0.5 * sp.speed, sp.output_every

    def pairs(v):
        return " ".join([fmt(v)] * 9)

    visc = f"fix visc free viscous {fmt(gamma)}\n" if damping == "viscous" else ""
    return f"""# 3D tension specimen, hosts/specimen3d, LIGGGHTS + cohesion dembond, damping {damping}
units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
read_data specimen3d.data
neighbor {fmt(0.5 * sp.r_max)} bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e8 1e8 1e8
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 3 {pairs(0.5)}
fix m4 all property/global coefficientFriction peratomtypepair 3 {pairs(sp.friction)}
fix m5 all property/global characteristicVelocity scalar 1.0
fix b1 all property/global dembondKn peratomtypepair 3 {pairs(sp.kn)}
fix b2 all property/global dembondKs peratomtypepair 3 {pairs(sp.ks)}
fix b3 all property/global dembondTensileStrength peratomtypepair 3 {pairs(sp.sigma_t)}
fix b4 all property/global dembondShearStrength peratomtypepair 3 {pairs(sp.sigma_s)}
fix b5 all property/global dembondFriction peratomtypepair 3 {pairs(sp.friction)}
fix b6 all property/global dembondFractureEnergy peratomtypepair 3 {pairs(sp.gf)}
variable dembond_law string exponential_softening
variable dembond_strength string stress
variable dembond_area_kind string sphere
pair_style gran model hooke tangential history cohesion dembond bond_gap_length {fmt(gap)} bond_reach {fmt(REACH)}
pair_coeff * *
group free type 1
group left type 2
group right type 3
timestep {fmt(sp.dt)}
fix integ free nve/sphere
{visc}fix gl left move linear {fmt(-half)} 0 0
fix gr right move linear {fmt(half)} 0 0
compute fl left reduce sum fx
compute fr right reduce sum fx
compute kef free ke
compute erf free erotate/sphere
variable vsq atom vx*vx+vy*vy+vz*vz
compute vsq free reduce sum v_vsq
variable F equal 0.5*(c_fl-c_fr)
variable st equal step
variable vs equal c_vsq
variable strain equal step*{fmt(sp.speed * sp.dt / sp.gauge)}
variable stress equal v_F/{fmt(sp.section)}
variable ek equal c_kef+c_erf
compute pgl all pair/gran/local id history
dump bonds all local {every} bonds.*.txt {" ".join("c_pgl[%d]" % (k + 1) for k in range(3 + HISTORY))}
thermo_style custom step v_strain v_stress v_F cpu
thermo_modify format float %.10g norm no
thermo {every * 20}
fix series all print 1 "${{st}} ${{F}} ${{vs}}" file force_every_step.txt screen no
fix out all print {every} "${{st}} ${{strain}} ${{stress}} ${{F}} ${{ek}}" file series.txt screen no
run {steps}
"""


def bond_sums(path, kn, ks, seen):
    """(bonds with a state, U, G_micro, softened, broken) from one dump of compute pair/gran/local
    id history: each row is id_i id_j, a periodic flag, then the pair's history values, the
    model's HISTORY first (state block, flag; Hooke's tangential history follows). LIGGGHTS drops
    a broken bond's history once its spheres separate: `seen` keeps each bond's last dissipated
    energy, so G_micro counts those bonds too (a broken bond's G no longer changes; what it
    dissipated since the last dump before it broke, at most 1e-6 of its A g_f past the
    remaining strength at which the library breaks it, is missed)."""
    n = u = soft = broken = contacts = 0
    present = set()
    lines = Path(path).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
    for line in lines[start:]:
        v = [float(x) for x in line.split()]
        h = v[3:3 + HISTORY]
        if h[16] == 0.0:   # the model's flag: no bond was made on this pair (a Hooke contact)
            contacts += 1
            continue
        n += 1
        # slots (include/dembond.h): 1 F_n, 2-4 F_s, 6 D_f, 7 broken, 11-12 dissipated
        fn, fs = h[1], math.sqrt(h[2] ** 2 + h[3] ** 2 + h[4] ** 2)
        u += fn * fn / (2 * kn) + fs * fs / (2 * ks)
        seen[(int(v[0]), int(v[1]))] = (h[11] + h[12], h[7] != 0.0)
        present.add((int(v[0]), int(v[1])))
        soft += h[7] == 0.0 and h[6] > 0.0
    g = sum(e for e, _ in seen.values())
    # broken: flagged, or gone (a bond is dropped only once broken and its spheres apart)
    broken = sum(1 for key, (_, b) in seen.items() if b or key not in present)
    return n, u, g, soft, broken, contacts


def to_csv(outdir, out, sp, damping, gamma):
    outdir = Path(outdir)
    w_at, wv_at = integrals(read_columns(outdir / "force_every_step.txt"), sp.dt, sp.speed,
                            gamma if damping == "viscous" else 0.0)
    rows, counts, seen = [], [], {}
    for s in read_columns(outdir / "series.txt"):
        k = int(float(s[0]))
        strain, stress, f, ek = map(float, s[1:5])
        try:
            n, u, g, soft, broken, contacts = bond_sums(outdir / f"bonds.{k}.txt", sp.kn, sp.ks, seen)
        except (OSError, StopIteration, ValueError):   # a run still going: its last dump unwritten
            break
        if k not in w_at:
            break
        counts.append(n)
        ed, w = wv_at[k], w_at.get(k, float("nan"))
        rows.append([k, k * sp.dt, strain, stress, f, w, u, ek, ed, g, w - u - ek - ed, soft, broken])
    print(f"bonds with a state: {counts[0]} at step {rows[0][0]} (file: {len(sp.b)}), {counts[-1]} "
          f"at the end, {len(seen)} seen (LIGGGHTS drops broken bonds whose spheres separated); "
          f"{contacts} unbonded pairs in contact at the end (Hooke)")
    write_csv(out, rows)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--csv", nargs=2, metavar=("OUTDIR", "OUT_CSV"))
    ap.add_argument("outdir", nargs="?")
    ap.add_argument("--specimen", default=str(HERE / "specimen.txt"))
    ap.add_argument("--max-strain", type=float)
    ap.add_argument("--damping", choices=("viscous", "none"), default="viscous")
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
    gap = bond_gap_length(a.specimen, sp)
    out = Path(a.outdir)
    out.mkdir(parents=True, exist_ok=True)
    write_data(sp, out / "specimen3d.data")
    (out / "in.tension3d").write_text(script(sp, steps, gap, a.damping, gamma))
    print(sp.summary())
    print(f"bond_gap_length {gap:g} m; damping {a.damping}"
          + (f", G = {gamma:.6g} N s/m" if a.damping == "viscous" else ""))
    print(f"wrote {out}/specimen3d.data and {out}/in.tension3d ({steps} steps); run: "
          f"cd {out} && LD_PRELOAD=$PLUGIN $LIGGGHTS -in in.tension3d")


if __name__ == "__main__":
    main(sys.argv[1:])
