"""Check 2: the paper's tension specimen (quick variant, section 3.2) in LAMMPS on 1 and 2 MPI
ranks, against the bundled driver on the same exported packing.

The driver (`dembond paper tension --quick --export-packing`) writes the model at the start of
loading: particles, bonds with their full state blocks (hex of the IEEE bits). LAMMPS reads it
as a data file, `dembond/import` sets the bond states bit for bit, and `fix dembond/cd` integrates
with the driver's central differences and local non-viscous damping (0.7). The bond style sums the
forces on each atom in the order of its bond list (the export's order), so the LAMMPS run is the
driver's arithmetic: the same trajectory on 1 and 2 ranks (2 ranks with a rebalance half way, so
atoms and their bond states change rank), and the driver's forces to its printed digits.

Default: the first N = 40,000 steps (past the peak at ~17,400; G_micro compared at step N).
--full: the whole run to 1 % of the peak (~640,000 steps), final G_micro; 1 rank, and 2 ranks
unless --full-ranks 1.
"""
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import argparse
import csv
import json
import subprocess
from pathlib import Path

from common import DEMBOND, Tally, require_host
import tension_lammps as T

PCT = 0.02      # the bar for peak load and G_micro against the driver
CURVE = 1e-3    # of the peak; measured: 1.2e-10, the driver curve's 10 printed digits


def driver(work, steps):
    cmd = [str(DEMBOND), "paper", "tension", "--quick", "--out", str(work / "driver"),
           "--export-packing", str(work / "quick.model"), "--quiet"]
    if steps:
        cmd += ["--max-steps", str(steps)]
    subprocess.run(cmd, check=True)
    summary = json.loads((work / "driver" / "summary.json").read_text())
    curve = {int(r["step"]): r for r in csv.DictReader(open(work / "driver" / "curve.csv"))}
    return summary, curve


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work", nargs="?", default="/tmp/dembond-lammps-tension")
    ap.add_argument("--steps", type=int, default=40000)
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--full-ranks", type=int, default=2)
    a = ap.parse_args()
    require_host()
    t = Tally()
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    summary, curve = driver(work, None if a.full else a.steps)
    steps = summary["steps"]
    model = work / "quick.model"
    any_row = next(r for k, r in curve.items() if k > 0)
    area = float(any_row["force_n"]) / float(any_row["stress_pa"])    # width x thickness
    peak_driver = summary["peak_stress_pa"] * area
    half = (steps // 2 // 200) * 200

    runs = {}
    ranks_list = [1] if a.full and a.full_ranks == 1 else [1, 2]
    for ranks in ranks_list:
        m, rows, wall, log, peak, final = T.run(model, work / f"r{ranks}", steps, ranks=ranks,
                                                balance_at=half, name=f"tension_{ranks}")
        runs[ranks] = (rows, peak, final, wall, log)
        print(f"     LAMMPS {ranks} rank(s): {steps} steps, {len(m.p)} particles, {len(m.b)} bonds, "
              f"{wall:.1f} s ({steps * len(m.p) / wall / 1e6:.2f} M particle-steps/s)")

    rows, peak, final, wall, log = runs[1]
    last = rows[max(rows)]
    t.check(max(rows) == steps, f"LAMMPS ran the driver's {steps} steps")
    u0 = rows[0]["c_db[4]"]
    t.check(abs(u0 - summary["elastic_energy_initial_j"]) <= 1e-12 * summary["elastic_energy_initial_j"],
            f"imported bond states: U_0 = {u0:.12g} J = driver's {summary['elastic_energy_initial_j']:.12g} J")
    worst = max(abs(rows[k]["v_F"] - float(curve[k]["force_n"])) for k in curve if k in rows)
    t.check(worst <= CURVE * peak_driver,
            f"force curve ({len([k for k in curve if k in rows])} rows): max |F - F_driver| = "
            f"{worst:.3e} N = {worst / peak_driver:.2e} of the peak (tol {CURVE:g})")
    rel = abs(peak - peak_driver) / peak_driver
    t.check(rel <= PCT, f"peak load {peak:.6f} N vs driver {peak_driver:.6f} N: {rel:.2e} (tol 2 %; "
            f"the driver's peak stress times the area from its CSV's 10 digits, {area!r} m^2)")
    g, gd = last["c_db[5]"], summary["g_micro_j"]
    rel = abs(g - gd) / gd
    t.check(rel <= PCT, f"G_micro at step {steps}: {g:.9f} J vs driver {gd:.9f} J: {rel:.2e} (tol 2 %)")
    t.check(int(last["c_db[2]"]) == summary["broken_bonds"] and int(last["c_db[3]"]) == summary["softened_bonds"],
            f"bonds broken / softened: {int(last['c_db[2]'])} / {int(last['c_db[3]'])}, driver "
            f"{summary['broken_bonds']} / {summary['softened_bonds']}")
    t.check(last["v_F"] < 0.9 * peak, f"past the peak: F = {last['v_F']:.1f} N at the last step")

    if 2 in runs:
        rows2, peak2, final2, wall2, log2 = runs[2]
        text = Path(log2).read_text()
        t.check("x cuts: 0 0.3 1" in text, "2 ranks: rebalanced half way (cut at x = 0.3): atoms change rank")
        t.check(final2 == final, "1 vs 2 ranks: final positions, velocities and spins identical to the bit")
        worst = max(abs(rows2[k][c] - rows[k][c]) / max(abs(rows[k][c]), 1e-300)
                    for k in rows for c in ("v_F", "c_db[4]", "c_db[5]", "f_cd") if rows[k][c] != 0)
        t.check(worst <= 1e-12 and all(rows2[k]["c_db[2]"] == rows[k]["c_db[2]"] and
                                       rows2[k]["c_db[3]"] == rows[k]["c_db[3]"] for k in rows),
                f"1 vs 2 ranks: grip force, U, G_micro, damping work within {worst:.1e} relative "
                f"(the same numbers summed over ranks in another order)")
        rel = abs(peak2 - peak) / peak
        t.check(rel <= 1e-14, f"1 vs 2 ranks: peak load {peak2!r} N vs {peak!r} N ({rel:.1e})")
        restart = work / "r1" / "half.restart"
        final3 = T.resume(model, restart, work / "resumed", steps, ranks=2)
        t.check(final3 == final, f"restart written on 1 rank at step {half}, continued on 2 ranks: "
                "final state identical to the bit (the bond states are in the restart file)")
    t.finish()


if __name__ == "__main__":
    main()
