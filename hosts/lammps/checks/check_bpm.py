"""Check 3: LAMMPS' own BPM bond `bpm/spring` (smooth no, gamma = 0: a brittle central spring
F = k (r0 - r) that breaks when |r - r0|/r0 > e_crit) against our contact bond in pure tension.

Mapping: k = K_n, e_crit = S_n/(K_n r0) with r0 = 2R the touching distance, so both break at the
opening S_n/K_n. The same two-particle pull (both atoms driven apart at a constant speed, the
opening per step 1/1000.37 of S_n/K_n) runs with each bond style; compared: the force at every
step before failure, the peak force and the failure displacement (first step without force).
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

from pathlib import Path

from common import DISC_MASS, PLUGIN, PREAMBLE_2D, Tally, fmt, require_host, run_lammps, thermo, two_particle_data

R, KN, KS, SN = 5e-3, 33e9, 16.5e9, 35e3
R0 = 2 * R
DU = SN / KN / 1000.37
STEPS = 1100


def script(style):
    if style == "bpm":
        bond = f"bond_style bpm/spring smooth no\nbond_coeff 1 {fmt(KN)} {fmt(SN / (KN * R0))} 0.0\n"
    else:
        bond = (f"bond_style dembond\nbond_coeff 1 contact_bond kn {fmt(KN)} ks {fmt(KS)} "
                f"tensile {fmt(SN)} shear {fmt(SN)} friction 0.5\n")
    return PREAMBLE_2D.format(cutoff=0.03) + f"""plugin load {PLUGIN}
read_data pull.data
{DISC_MASS}{bond}set atom 1 vx {fmt(-DU / 2)}
set atom 2 vx {fmt(DU / 2)}
timestep 1
fix move all dembond/cd driven yes
compute bl all bond/local force
compute f all reduce sum c_bl inputs local
variable sep equal x[2]-x[1]-{fmt(R0)}
thermo_style custom step c_f bonds v_sep
thermo_modify format float %.17g
thermo 1
run {STEPS}
"""


def summary(rows):
    """Peak tension (N), the opening at the peak and at the first step without force (m)."""
    peak = max(rows, key=lambda r: -r["c_f"])
    fail = next(r for r in rows if r["Step"] > 0 and r["c_f"] == 0.0)
    return -peak["c_f"], peak["v_sep"], fail["v_sep"], int(fail["Step"])


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-bpm")
    work.mkdir(parents=True, exist_ok=True)
    (work / "pull.data").write_text(two_particle_data(R))
    bpm = thermo(run_lammps(script("bpm"), work, "bpm_spring")[0])
    ours = thermo(run_lammps(script("dembond"), work, "dembond_contact")[0])
    pb, ub, fb, sb = summary(bpm)
    po, uo, fo, so = summary(ours)
    print(f"     bpm/spring:   peak {pb:.9f} N at opening {ub:.6e} m, no force from step {sb} (opening {fb:.6e} m)")
    print(f"     contact bond: peak {po:.9f} N at opening {uo:.6e} m, no force from step {so} (opening {fo:.6e} m)")
    t.check(abs(pb - po) <= 1e-9 * po, f"peak force: bpm/spring {pb:.9f} N, contact bond {po:.9f} N ({abs(pb - po) / po:.1e})")
    t.check(sb == so, f"failure at the same step ({sb}), opening {fb:.6e} m vs {fo:.6e} m")
    t.check(abs(po - SN) <= 1e-3 * SN, f"peak within one step of S_n = {SN:g} N ({(SN - po) / SN:.1e} below)")
    pre = [(a, b) for a, b in zip(bpm, ours) if 0 < a["Step"] < sb]
    worst = max(abs(a["c_f"] - b["c_f"]) / abs(b["c_f"]) for a, b in pre)
    t.check(worst <= 1e-9, f"force at each of the {len(pre)} steps before failure: max relative difference {worst:.1e}")
    t.check(bpm[-1]["Bonds"] == 0 and ours[-1]["Bonds"] == 1,
            "after failure: the BPM bond is deleted (type 0); ours stays as a frictional contact carrying no tension")
    t.finish()


if __name__ == "__main__":
    main()
