"""Throughput of bond_style dembond and of LAMMPS' bpm/spring and bpm/rotational on the same
scene: a hexagonal layer of 10,000 disks (R = 1 mm) with 29,601 bonds, the two outer columns on
each side pulled apart at 0.05 m/s for 2,000 steps, on 1 and 2 MPI ranks. All use the same
integrator (fix dembond/cd, local damping 0.7), so the difference is the bond style. Prints
particle-steps per second from LAMMPS' loop time, and the share of the Bond section.

dembond: exponential softening, the tension specimen's parameters (K_n = 32 GN/m, K_s = 16 GN/m,
sigma_t = sigma_s = 2.1 MPa, g_f = 40 N/m). bpm/spring: k = K_n, e_crit = S_n/(K_n r0), gamma = 0,
smooth no. bpm/rotational (normal, shear, twisting and bending springs: the BPM bond closest to
ours): K_r = K_n, K_s, K_t = K_b = K_s R^2, critical forces S_n = S_s, critical torques that
never bind, no damping. fix dembond/cd does not integrate the atoms' orientations, which
bpm/rotational reads for its twisting and bending, so its row is a throughput figure, not a
physical run; 398 of its 29,601 bonds (1.3 %, at the grips) break in the first 500 steps (its
criterion sums the ratios of the normal and shear forces to theirs), the rest are computed at
every step.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import math
import os
import re
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "checks"))
from common import PLUGIN, PREAMBLE_2D, fmt, require_host, run_lammps  # noqa: E402
import hex_layer  # noqa: E402

R, RHO, KN, KS, SIG = 1e-3, 2400.0, 32e9, 16e9, 2.1e6
STEPS = 2000


def script(style, plugin=PLUGIN):
    m = RHO * math.pi * R * R
    dt = 0.8 * math.sqrt(m / (6 * (KN + KS)))
    if style == "dembond":
        bond = ("bond_style dembond\nbond_coeff 1 exponential_softening "
                f"kn {KN!r} ks {KS!r} tensile {SIG!r} shear {SIG!r} friction 0.5 gf 40 strength stress\n")
    elif style == "bpm/spring":
        s_n = SIG * 2 * R
        bond = f"bond_style bpm/spring smooth no\nbond_coeff 1 {KN!r} {s_n / (KN * 2 * R)!r} 0.0\n"
    else:
        # Kr Ks Kt Kb Fcr Fcs Tct Tcb gamma_r gamma_s gamma_t gamma_b: the springs K_n, K_s and
        # K_s R^2 for twisting and bending, the critical forces S_n = S_s = sigma 2R, critical
        # torques that never bind (ours carry no moment), no damping.
        f_c = SIG * 2 * R
        t_c = 1e6 * f_c * R
        coeffs = [KN, KS, KS * R * R, KS * R * R, f_c, f_c, t_c, t_c, 0.0, 0.0, 0.0, 0.0]
        bond = "bond_style bpm/rotational\nbond_coeff 1 " + " ".join(repr(c) for c in coeffs) + "\n"
    return PREAMBLE_2D.format(cutoff=6 * R) + f"""processors * * 1
plugin load {plugin}
read_data hex.data
set group all mass {fmt(m)}
{bond}group free type 1
group left type 2
group right type 3
group grips type 2 3
velocity left set -0.05 0 0
velocity right set 0.05 0 0
timestep {fmt(dt)}
neighbor {fmt(R)} bin
fix cd free dembond/cd damping 0.7
fix grip grips dembond/cd driven yes
thermo 1000
run {STEPS}
"""


def parse(log):
    text = Path(log).read_text()
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    bond = re.search(r"^Bond\s+\|\s*\S+\s*\|\s*(\S+)", text, re.M)
    t, n_atoms = float(loop.group(1)), int(loop.group(4))
    return n_atoms * STEPS / t, (float(bond.group(1)) / t if bond else float("nan")), t


def main():
    require_host()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-lammps-bench")
    work.mkdir(parents=True, exist_ok=True)
    n, nb = hex_layer.write(work / "hex.data", radius=R)
    print(f"hexagonal layer: {n} disks, {nb} bonds, {STEPS} steps")
    print(f"{'bond style':<14}{'ranks':>6}{'M particle-steps/s':>20}{'Bond share':>12}{'loop s':>9}")
    # DEMBOND_BENCH_BASELINE_PLUGIN: another build of the plugin (e.g. from an older commit),
    # run as the row "dembond/base" in the same run for a side-by-side comparison
    base = os.environ.get("DEMBOND_BENCH_BASELINE_PLUGIN")
    runs = [("dembond", "dembond", PLUGIN)] + ([("dembond/base", "dembond", base)] if base else [])
    runs += [(style, style, PLUGIN) for style in ("bpm/spring", "bpm/rotational")]
    rates = {}
    for label, style, plugin in runs:
        for ranks in (1, 2):
            log, _ = run_lammps(script(style, plugin), work, f"{label.replace('/', '_')}_{ranks}", ranks=ranks)
            rate, share, t = parse(log)
            rates[label, ranks] = rate
            print(f"{label:<14}{ranks:>6}{rate / 1e6:>20.2f}{share:>12.0%}{t:>9.2f}", flush=True)
    for ranks in (1, 2):
        print(f"dembond / bpm/spring on {ranks} rank{'s' if ranks > 1 else ''}: "
              f"{rates['dembond', ranks] / rates['bpm/spring', ranks]:.2f}x; "
              f"/ bpm/rotational: {rates['dembond', ranks] / rates['bpm/rotational', ranks]:.2f}x"
              + (f"; /base: {rates['dembond', ranks] / rates['dembond/base', ranks]:.2f}x" if base else ""))


if __name__ == "__main__":
    main()
