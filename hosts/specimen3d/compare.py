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


def figures(c, common_strain):
    k = max(range(len(c["stress_pa"])), key=lambda i: c["stress_pa"][i])
    out = dict(peak=c["stress_pa"][k], strain_peak=c["strain"][k], strain_end=c["strain"][-1],
               g_end=c["dissipated_unload_j"][-1],
               g_common=interp(c["strain"], c["dissipated_unload_j"], common_strain))
    for key in ("dissipated_bonds_j", "dissipated_secant_j"):
        if key in c:
            out[key] = c[key][-1]
    return out


def rel(a, b):
    return (a - b) / b if b else math.nan


def table(labels, figs, common):
    ref = figs[0]
    lines = ["| code | peak stress (MPa) | strain at peak | dissipated, end (J) | strain at end | "
             "dissipated at strain %.3e (J) | vs %s: peak | strain at peak | dissipated at %.3e |"
             % (common, labels[0], common),
             "|---|---|---|---|---|---|---|---|---|"]
    for lab, f in zip(labels, figs):
        lines.append("| %s | %.5g | %.5g | %.5g | %.4g | %.5g | %+.2f %% | %+.2f %% | %+.2f %% |" % (
            lab, f["peak"] / 1e6, f["strain_peak"], f["g_end"], f["strain_end"], f["g_common"],
            100 * rel(f["peak"], ref["peak"]), 100 * rel(f["strain_peak"], ref["strain_peak"]),
            100 * rel(f["g_common"], ref["g_common"])))
    extra = []
    for lab, f in zip(labels, figs):
        for key, what in (("dissipated_bonds_j", "bond-level fracture energy G_micro"),
                          ("dissipated_secant_j", "W - U_secant - E_k - E_damping (CPM's stored energy)")):
            if key in f:
                extra.append("- %s: %s at the end %.5g J" % (lab, what, f[key]))
    return "\n".join(lines + [""] + extra) + "\n"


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
