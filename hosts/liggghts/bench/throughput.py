"""Throughput of `cohesion dembond` against LIGGGHTS' own hooke/history on the same scene.

A simple cubic block of N x N x N spheres (R = 5 mm, spacing 2R (1 - 1e-5): every lattice
neighbour overlaps by 0.1 um, so Hooke computes a contact at each of them as the bonds do), the
two bottom layers held, the two top layers pulled up at 0.05 m/s, fix nve/sphere for the rest,
`pair_style gran model hooke tangential history` with and without `cohesion dembond`
(exponential softening, the section 3.1 bond with g_f = 2500 J/m^2), 1 and 2 ranks.
Particle-steps per second from LIGGGHTS' loop time. Usage:
    python3 hosts/liggghts/bench/throughput.py [N=16] [steps=1000] [workdir]
"""
import sys
from pathlib import Path

sys.dont_write_bytecode = True
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "checks"))

from common import fmt, preamble, require_host, run_liggghts  # noqa: E402

R = 5e-3


def script(n, steps, cohesion):
    a = 2 * R * (1.0 - 1e-5)
    lo, hi = (-a, -a, -a), (n * a, n * a, n * a + 0.01)
    s = preamble((lo, hi), 2e-5, law="exponential_softening", settings="bond_gap 1e-9", cohesion=cohesion)
    s += f"lattice custom {fmt(a)} a1 1 0 0 a2 0 1 0 a3 0 0 1 basis 0 0 0\n"
    s += f"region blk block 0 {fmt((n - 0.5) * a)} 0 {fmt((n - 0.5) * a)} 0 {fmt((n - 0.5) * a)} units box\n"
    s += "create_atoms 1 region blk\n"
    zb, zt = 1.5 * a, (n - 2.5) * a
    s += f"""set atom * diameter {fmt(2 * R)} density 2500
region rb block INF INF INF INF INF {fmt(zb)} units box
region rt block INF INF INF INF {fmt(zt)} INF units box
group bottom region rb
group top region rt
group free subtract all bottom top
fix hold bottom move linear 0 0 0
fix grip top move linear 0 0 0.05
fix integ free nve/sphere
timestep 1e-7
thermo 500
run 10
run {steps}
"""
    return s


def loop_rate(log):
    """Particle-steps per second of the last run in a LIGGGHTS log."""
    line = [l for l in Path(log).read_text(errors="replace").splitlines() if l.startswith("Loop time of")][-1]
    w = line.split()
    seconds, steps, atoms = float(w[3]), int(w[8]), int(w[11])
    return atoms * steps / seconds, atoms


def main():
    require_host()
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 16
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    work = Path(sys.argv[3] if len(sys.argv) > 3 else "/tmp/dembond-liggghts-bench")
    print(f"{n}^3 = {n ** 3} spheres, {steps} steps; particle-steps/s (M)")
    print(f"{'pair style':<48} {'1 rank':>8} {'2 ranks':>8}")
    for cohesion, name in ((False, "gran hooke tangential history"),
                           (True, "gran hooke tangential history cohesion dembond")):
        rates = []
        for ranks in (1, 2):
            log, _ = run_liggghts(script(n, steps, cohesion), work, f"bench_{int(cohesion)}_{ranks}", ranks=ranks)
            rate, atoms = loop_rate(log)
            rates.append(rate)
        print(f"{name:<48} {rates[0] / 1e6:8.2f} {rates[1] / 1e6:8.2f}", flush=True)


if __name__ == "__main__":
    main()
