"""Check 2: which pairs bond, broken bonds stay broken, and 1 vs 2 MPI ranks on a bonded block.

Formation and breakage (contact bond, R = 5 mm): pair P touches at the start (2R (1 + 1e-12)
apart), pair Q starts 2R (1 + 1e-4) apart (1 um). fix move pulls atoms 2 and 4 away by 2 um,
pushes them back by 4 um (both pairs then overlap) and pulls them away again by 4 um. With
bond_gap 1e-9 only P bonds (with bond_form no, none): it holds S_n in tension, breaks, and afterwards it and Q only ever
repel (the host's Hooke contact). With bond_gap 2e-4 Q bonds too and holds S_n; with
bond_gap_length 2e-6 m (an absolute gap) Q bonds, with 5e-7 m it does not.

Block: 6 x 6 x 8 spheres on a simple cubic lattice (bonds along its edges), exponential softening,
the two bottom layers held, the two top layers pulled up (and a little sideways, so the bonds
turn, slide and roll) until the grip force is gone; fix nve/sphere for the rest. Run on 1 and on
2 ranks (split across x): the grip force history and the final positions, velocities and spins
are compared.
"""
import re
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

from common import SN, Tally, fmt, preamble, require_host, run_liggghts, thermo

R = 5e-3
DT = 1e-7
V = 0.01          # m/s: 1 nm per step in the formation check


def formation_script(gap, cohesion=True, extra="", q_rel=1e-4, ntypes=1):
    s = preamble(((-0.05, -0.05, -0.05), (0.05, 0.05, 0.05)), 0.001, ntypes=ntypes, law="contact_bond",
                 settings=f"bond_gap {fmt(gap)} {extra}", cohesion=cohesion)
    for y, rel in ((-0.02, 1e-12), (0.02, q_rel)):
        s += f"create_atoms 1 single {fmt(-R)} {fmt(y)} 0 units box\n"
        s += f"create_atoms 1 single {fmt(R + 2 * R * rel)} {fmt(y)} 0 units box\n"
    s += f"""set atom * diameter {fmt(2 * R)} density 2500
group left id 1 3
group right id 2 4
fix hold left move linear 0 0 0
variable fp equal fx[1]
variable fq equal fx[3]
timestep {fmt(DT)}
thermo_style custom step v_fp v_fq
thermo_modify format float %.17g norm no
thermo 10
fix pull right move linear {fmt(V)} 0 0
run 2000
unfix pull
fix push right move linear {fmt(-V)} 0 0
run 4000
unfix push
fix pull2 right move linear {fmt(V)} 0 0
run 4000
"""
    return s


def check_formation(t, work):
    rows = thermo(run_liggghts(formation_script(1e-9), work, "formation")[0])
    p1 = [r for r in rows if r["Step"] <= 2000]
    later = [r for r in rows if r["Step"] > 2000]
    peak_p = max(r["fp"] for r in p1)
    t.check(abs(peak_p - SN) <= 1e-3 * SN,
            f"P (touching at the start) bonded: peak tension {peak_p:.6g} N = S_n {SN:g} N within 1e-3")
    t.check(abs(p1[-1]["fp"]) <= 1e-9 * SN, f"P broken by the end of the pull: force {p1[-1]['fp']:.3g} N")
    t.check(max(abs(r["fq"]) for r in p1) == 0.0, "Q (1 um apart, bond_gap 1e-9) carries nothing while apart")
    host = thermo(run_liggghts(formation_script(1e-9, cohesion=False), work, "formation_host")[0])
    dp = max(abs(r["fp"] - h["fp"]) for r, h in zip(later, host[len(p1):]))
    dq = max(abs(r["fq"] - h["fq"]) for r, h in zip(rows, host))
    t.check(len(host) == len(rows) and dp == 0.0 and min(r["fp"] for r in later) < 0.0,
            f"P after breakage: the host's Hooke contact alone (max difference {dp:.3g} N from a run "
            f"without cohesion; min {min(r['fp'] for r in later):.4g} N while pushed): it stays broken")
    t.check(dq == 0.0 and min(r["fq"] for r in later) < 0.0,
            f"Q, in contact later: the host's contact alone (difference {dq:.3g} N): no bond forms later")
    off = thermo(run_liggghts(formation_script(1e-9, extra="bond_form no"), work, "formation_off")[0])
    d = max(max(abs(r["fp"] - h["fp"]), abs(r["fq"] - h["fq"])) for r, h in zip(off, host))
    t.check(len(off) == len(host) and d == 0.0, f"bond_form no: no bond at all (difference {d:.3g} N from the host alone)")
    rows = thermo(run_liggghts(formation_script(2e-4), work, "formation_gap")[0])
    peak_q = max(r["fq"] for r in rows if r["Step"] <= 2000)
    t.check(abs(peak_q - SN) <= 1e-3 * SN, f"with bond_gap 2e-4, Q (1 um gap) bonded: peak {peak_q:.6g} N")
    # bond_gap_length h (m): a pair bonds if r - r_i - r_j <= h; Q's gap is 1 um
    for h, bonded in ((2e-6, True), (5e-7, False)):
        rows = thermo(run_liggghts(formation_script(0.0, extra=f"bond_gap_length {h!r}"), work, f"formation_len_{h:g}")[0])
        first = [r for r in rows if r["Step"] <= 2000]
        peak_p, peak_q = max(r["fp"] for r in first), max(abs(r["fq"]) for r in first)
        ok_q = abs(peak_q - SN) <= 1e-3 * SN if bonded else peak_q == 0.0
        t.check(abs(peak_p - SN) <= 1e-3 * SN and ok_q,
                f"bond_gap_length {h:g} m: P bonded (peak {peak_p:.6g} N), Q (1 um gap) "
                f"{'bonded' if bonded else 'not bonded'} (peak {peak_q:.6g} N)")


def check_type_pairs(t, work):
    """Two atom types: dembond_law exponential_softening for every pair but the 1-2 pair, which
    `dembond_law_1_2 contact_bond` makes brittle (Q touching too, atom 4 of type 2)."""
    s = formation_script(1e-9, q_rel=1e-12, ntypes=2).replace(
        "variable dembond_law string contact_bond",
        "variable dembond_law string exponential_softening\nvariable dembond_law_1_2 string contact_bond")
    s = s.replace("group left id 1 3", "set atom 4 type 2\ngroup left id 1 3")
    rows = [r for r in thermo(run_liggghts(s.split("run 2000")[0] + "run 2000\n", work, "type_pairs")[0])]
    fp, fq = [r["fp"] for r in rows], [r["fq"] for r in rows]
    t.check(abs(max(fq) - SN) <= 1e-3 * SN and fq[-1] == 0.0 and abs(max(fp) - SN) <= 2e-3 * SN and fp[-1] > 0.1 * SN,
            f"type pair 1-2 brittle (peak {max(fq):.6g} N, then {fq[-1]:.3g} N), 1-1 softening "
            f"(peak {max(fp):.6g} N, still {fp[-1]:.6g} N at 2 um)")


NX, NY, NZ = 6, 6, 8


def block_script(steps, dump):
    a = 2 * R * (1.0 + 1e-12)
    # x from -a to 5a + 6 um: on 2 ranks the cut lies 3 um to the right of the column at x = 2a,
    # which the grip's sideways motion (6 um) carries across; the 4 um skin re-neighbours every
    # few hundred steps, so the bond states travel with their atoms and between ranks.
    lo = (-a, -a, -a)
    hi = ((NX - 1) * a + 6e-6, NY * a, NZ * a + 0.01)
    s = preamble((lo, hi), 4e-6, law="exponential_softening", settings="bond_gap 1e-9")
    for k in range(NZ):
        for j in range(NY):
            for i in range(NX):
                s += f"create_atoms 1 single {fmt(i * a)} {fmt(j * a)} {fmt(k * a)} units box\n"
    zb, zt = 1.5 * a, (NZ - 2.5) * a
    s += f"""set atom * diameter {fmt(2 * R)} density 2500
region rb block INF INF INF INF INF {fmt(zb)} units box
region rt block INF INF INF INF {fmt(zt)} INF units box
group bottom region rb
group top region rt
group free subtract all bottom top
fix hold bottom move linear 0 0 0
fix grip top move linear {fmt(0.2 * V * 5)} 0 {fmt(V * 5)}
fix integ free nve/sphere
compute ftop top reduce sum fz
variable xg equal x[{NX * NY * (NZ - 1) + 3}]
timestep {fmt(DT)}
thermo_style custom step c_ftop v_xg
thermo_modify format float %.17g norm no
thermo 100
run {steps}
write_dump all custom {dump} id x y z vx vy vz omegax omegay omegaz modify sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
"""
    return s


def read_dump(path):
    lines = Path(path).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return {int(l.split()[0]): [float(x) for x in l.split()[1:]] for l in lines[start:]}


def check_block(t, work, steps=6000):
    out = {}
    for ranks in (1, 2):
        log, wall = run_liggghts(block_script(steps, f"block{ranks}.dump"), work, f"block{ranks}", ranks=ranks)
        out[ranks] = (thermo(log), read_dump(Path(work) / f"block{ranks}.dump"), wall)
        print(f"block on {ranks} rank(s): {steps} steps, {len(out[ranks][1])} spheres, {wall:.1f} s")
    log2 = (Path(work) / "block2.log").read_text(errors="replace")
    builds = [int(l.split()[-1]) for l in log2.splitlines() if l.startswith("Neighbor list builds")]
    xg = [r["xg"] for r in out[2][0]]
    cut = ((NX - 1) * 2 * R * (1.0 + 1e-12) + 6e-6 - 2 * R * (1.0 + 1e-12)) / 2.0
    t.check(bool(builds) and builds[-1] >= 5 and xg[0] < cut < xg[-1],
            f"2 ranks: {builds[-1] if builds else 0} neighbour list builds, a gripped atom crossed the cut "
            f"(x {xg[0]:.9f} -> {xg[-1]:.9f} m, cut at {cut:.9f} m)")
    f1 = [r["ftop"] for r in out[1][0]]
    f2 = [r["ftop"] for r in out[2][0]]
    peak = max(abs(x) for x in f1)
    t.check(peak > 0.0 and abs(f1[-1]) <= 0.01 * peak,
            f"block pulled to failure: peak grip force {peak:.6g} N, last {f1[-1]:.3g} N (<= 1 % of the peak)")
    dforce = max(abs(a - b) for a, b in zip(f1, f2)) / peak
    a, b = out[1][1], out[2][1]
    same = sorted(a) == sorted(b)
    dx = max(abs(a[k][c] - b[k][c]) for k in a for c in range(3)) if same else float("inf")
    dv = max(abs(a[k][c] - b[k][c]) for k in a for c in range(3, 6)) if same else float("inf")
    dw = max(abs(a[k][c] - b[k][c]) for k in a for c in range(6, 9)) if same else float("inf")
    bits = same and all(a[k] == b[k] for k in a)
    t.check(len(f1) == len(f2) and dforce <= 1e-6 and dx <= 1e-9 * R,
            f"1 vs 2 ranks: grip force within {dforce:.2e} of the peak, positions within {dx:.2e} m, "
            f"velocities {dv:.2e} m/s, spins {dw:.2e} rad/s; bit-identical: {bits}")


def refusal(t, work, name, changes, expect):
    """An input with one bad entry must stop with the library's (or the model's) message."""
    s = formation_script(1e-9)
    for old, new in changes:
        assert old in s, old
        s = s.replace(old, new)
    try:
        run_liggghts(s.split("run 2000")[0] + "run 1\n", work, "refused_" + re.sub(r"[^a-z0-9]+", "_", name))
        text = "(it ran)"
    except RuntimeError as e:
        text = str(e)
    # LIGGGHTS' own error line (OpenMPI's abort may add ORTE_ERROR_LOG lines of its own)
    line = next((l for l in text.splitlines() if re.match(r"ERROR( on proc \d+)?: ", l)), text.splitlines()[0])
    t.check(all(e in line for e in expect), f"refused {name}: {line.strip()[:200]}")


def check_refusals(t, work):
    refusal(t, work, "an unknown law", [("string contact_bond", "string brittle")],
            ("contact_bond", "linear_softening", "exponential_softening"))
    refusal(t, work, "an unknown inversion method",
            [("string contact_bond", "string contact_bond\nvariable dembond_inversion string paper")],
            ("paper_newton", "lambert_w"))
    refusal(t, work, "newton_relative_tolerance 2e-3", [("bond_gap 1e-09", "bond_gap 1e-09 newton_relative_tolerance 2e-3")],
            ("newton_relative_tolerance", "0.001"))
    refusal(t, work, "bond_gap with bond_gap_length", [("bond_gap 1e-09", "bond_gap 1e-09 bond_gap_length 1e-6")],
            ("not both",))
    refusal(t, work, "g_f 25 J/m^2 on the sphere area (snap-back)",
            [("string contact_bond", "string exponential_softening"),
             ("dembondFractureEnergy peratomtypepair 1 2500.0", "dembondFractureEnergy peratomtypepair 1 25.0")],
            ("snap",))


def check_reach(t, work):
    """An intact bond pulled past half of bond_reach must stop the run, not vanish unseen."""
    s = formation_script(1e-9, extra="bond_reach 1e-4").replace("string contact_bond", "string exponential_softening")
    try:
        run_liggghts(s.split("unfix pull")[0], work, "reach")
        text = "(it ran)"
    except RuntimeError as e:
        text = str(e)
    line = next((l for l in text.splitlines() if re.match(r"ERROR( on proc \d+)?: ", l)), text.splitlines()[0])
    t.check("raise bond_reach" in line and "atoms 1 and 2" in line,
            f"a bond opened past half of bond_reach 1e-4 stops: {line.strip()[:200]}")


def main():
    require_host()
    t = Tally()
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/dembond-liggghts-usage")
    check_refusals(t, work)
    check_reach(t, work)
    check_formation(t, work)
    check_type_pairs(t, work)
    check_block(t, work)
    t.finish()


if __name__ == "__main__":
    main()
