#!/usr/bin/python3
"""Stress-strain curves of the 3D tension specimen from several codes, on one chart, and a table.

  /usr/bin/python3 hosts/specimen3d/compare.py [--out DIR] LABEL=CSV [LABEL=CSV ...]

e.g. `compare.py "LAMMPS dembond=results/specimen3d/lammps_dembond.csv"
"LIGGGHTS dembond=results/specimen3d/liggghts_dembond.csv" "YADE CPM=results/specimen3d/yade_cpm.csv"`.
The first CSV is the reference of the relative differences. Each CSV needs the columns strain,
stress_pa and dissipated_unload_j (W - U - E_k - E_damping, U the stored energy with elastic
unloading, F^2/2K per bond; the same route for every code); dissipated_bonds_j (the library's
G_micro) and dissipated_secant_j (CPM's convention) are reported where present. Writes
DIR/stress_strain.svg, .png and comparison.md (DIR defaults to results/specimen3d).
"""
import argparse
import csv
import math
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = Path(__file__).resolve().parent.parent.parent


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    return cols


def interp(xs, ys, x):
    """Linear interpolation of ys(xs) at x (xs increasing); nan outside."""
    if x < xs[0] or x > xs[-1]:
        return math.nan
    for a in range(1, len(xs)):
        if xs[a] >= x:
            t = (x - xs[a - 1]) / (xs[a] - xs[a - 1]) if xs[a] > xs[a - 1] else 1.0
            return ys[a - 1] + t * (ys[a] - ys[a - 1])
    return ys[-1]


def own_key(c):
    """The code's own dissipated energy: the library's G_micro (dembond hosts) or CPM's secant
    convention (YADE)."""
    for key in ("dissipated_bonds_j", "dissipated_secant_j"):
        if key in c:
            return key
    return None


def figures(c, common_strain):
    k = max(range(len(c["stress_pa"])), key=lambda i: c["stress_pa"][i])
    own = own_key(c)
    return dict(peak=c["stress_pa"][k], strain_peak=c["strain"][k], strain_end=c["strain"][-1],
                g=interp(c["strain"], c["dissipated_unload_j"], common_strain),
                g_own=interp(c["strain"], c[own], common_strain) if own else math.nan,
                own=own or "-")


def rel(a, b):
    return (a - b) / b if b else math.nan


def table(labels, figs, common):
    ref = figs[0]
    lines = ["Dissipated energies at the common strain %.4e (the smallest final strain); "
             "differences relative to %s." % (common, labels[0]), "",
             "| code | peak stress (MPa) | strain at peak | G = W - U - E_k - E_d (J) | own G (J) | own G is | "
             "peak | strain at peak | G | own G |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for lab, f in zip(labels, figs):
        lines.append("| %s | %.5g | %.5g | %.5g | %.5g | %s | %+.2f %% | %+.2f %% | %+.2f %% | %+.2f %% |" % (
            lab, f["peak"] / 1e6, f["strain_peak"], f["g"], f["g_own"], f["own"],
            100 * rel(f["peak"], ref["peak"]), 100 * rel(f["strain_peak"], ref["strain_peak"]),
            100 * rel(f["g"], ref["g"]), 100 * rel(f["g_own"], ref["g_own"])))
    lines += ["", "U = sum F_n^2/(2K_n) + F_s^2/(2K_s) (elastic unloading, dembond's stored energy); "
              "own G: dissipated_bonds_j = the library's G_micro, dissipated_secant_j = W - U_secant - "
              "E_k - E_d with CPM's secant stored energy. Peak from the output rows."]
    return "\n".join(lines) + "\n"


def plot(labels, curves, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for lab, c in zip(labels, curves):
        ax.plot([e * 1e3 for e in c["strain"]], [s / 1e6 for s in c["stress_pa"]], label=lab, lw=1.4)
    ax.set_xlabel("nominal strain (grip displacement / gauge length) (10$^{-3}$)")
    ax.set_ylabel("nominal stress (grip force / cross-section) (MPa)")
    ax.set_title("3D bonded packing, uniaxial tension, exponential softening bond")
    ax.grid(True, lw=0.3)
    ax.legend()
    fig.tight_layout()
    for ext in ("svg", "png"):
        fig.savefig(out / ("stress_strain." + ext), dpi=150)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(REPO / "results" / "specimen3d"))
    ap.add_argument("runs", nargs="+", help="LABEL=CSV")
    a = ap.parse_args()
    labels, curves = [], []
    for spec in a.runs:
        lab, path = spec.split("=", 1)
        labels.append(lab)
        curves.append(load(path))
    common = min(c["strain"][-1] for c in curves)
    figs = [figures(c, common) for c in curves]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    plot(labels, curves, out)
    text = table(labels, figs, common)
    (out / "comparison.md").write_text(text)
    print(text)
    print("wrote %s/stress_strain.svg, stress_strain.png, comparison.md" % out)


if __name__ == "__main__":
    sys.exit(main())
