#!/usr/bin/env python3
"""Append speed figures to results/speed_history.csv, the one record of speed over time.

Reads the output of a speed command on stdin, picks out its headline figures and appends one row
per figure, with the date (UTC), the commit (`git rev-parse --short HEAD`, a trailing `+` when
tracked files outside results/ have uncommitted changes) and the CPU (`model name` in
/proc/cpuinfo). Recognized, wherever they appear in the text:

  - the laws bench (`cargo bench --bench laws`): ns per bond update of the batched Rust entry
    (`api::update_batch`) per law, state and batch size; the memory floor; the inversion table's
    ns and largest relative error of the main methods;
  - the driver bench (`cargo bench --bench driver`): the side-by-side layer's particle-steps/s
    per start of the inversion and thread configuration;
  - hosts/yade/bench/run.sh, hosts/lammps/bench/throughput.py (2D layer), throughput_3d.py (3D
    block, benchmark lammps_block3d) and hosts/liggghts/bench/throughput.py: particle-steps/s
    per law or bond style and thread/rank count;
  - scripts/speed_ratio.sh: the driver-to-YADE ratios (median, range, best against best);
  - scripts/speed_builds.sh: the medians of the new/old ratios;
  - scripts/abi_calls.sh: the C ABI's ns and instructions per call of each entry (the old
    build's figure, when it ran one, in the note).

Where one text holds both the driver's layer and YADE CPM (scripts/speed.sh), the one-thread
ratio of that run is added too.

  cargo bench --bench laws | python3 scripts/speed_record.py --command "cargo bench --bench laws"
  python3 scripts/speed_record.py --command "bash scripts/speed.sh" < results/speed/speed.txt
  python3 scripts/speed_record.py --dry-run < FILE     # print the rows, append nothing

Columns: date_utc, commit, cpu, benchmark, figure, value, unit, command, note. The rows taken over
from the dated logs that this file replaced (2026-12-14 to 20) name their log in the note as
FILE@COMMIT: `git show COMMIT:results/FILE` prints it.
"""

import argparse
import csv
import datetime
import os
import re
import subprocess
import sys

COLUMNS = ["date_utc", "commit", "cpu", "benchmark", "figure", "value", "unit", "command", "note"]
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HISTORY = os.path.join(ROOT, "results", "speed_history.csv")

# The inversion table's methods kept in the record (the others are tolerances in between).
INVERSION_METHODS = {
    "paper_newton tol 1e-6 m",
    "paper_newton tol 1e-12 m",
    "paper_newton_from_estimate tol 1e-12 m",
    "log_newton",
    "lambert_w",
    "paper_newton_from_force, on the surface",
    "paper_newton_from_force, start 1 % above",
    "paper_newton_from_force, start 10 % below",
    "stored kappa (no inversion)",
}

M_RATE = "M particle-steps/s"


def bonds_label(n):
    """100000 -> 1e5 (a power of ten), else the number as it is."""
    n = int(n)
    e = len(str(n)) - 1
    return f"1e{e}" if n == 10**e else str(n)


def rate_m(x):
    """A rate in particle-steps/s as M particle-steps/s, five significant digits."""
    return f"{float(x) / 1e6:.5g}"


LAW_ROW = re.compile(r"^(\S+)\s+(\S+)\s+(\d+)\s+api::update_batch\s+([\d.]+)\s+[\d.]+\s*$")
FLOOR_ROW = re.compile(r"^\s*(\d+) blocks\s+([\d.]+) ns\s*$")
INV_ROW = re.compile(r"^(.+?)\s{2,}([\d.]+)\s+([\d.]+e[+-]?\d+|exact)\b")
LAYER_HEAD = re.compile(r"^side-by-side hexagonal layer(?:, (.+?))?: \d+ particles, \d+ bonds, (\d+) steps")
LAYER_ROW = re.compile(r"^(1 thread|2 threads, parallel bond pass|2 threads, default \(auto\))\s+[\d.]+\s+([\d.e+]+)\s")
YADE_ROW = re.compile(r"^(cpm|cohfrict)\s+-j(\d+)\s+([\d.]+) M particle-steps/s")
LAMMPS_ROW = re.compile(r"^(dembond|dembond/base|bpm/spring|bpm/rotational)\s+(\d+)\s+([\d.]+)\s+\d+%\s+[\d.]+\s*$")
LAMMPS_HEAD = re.compile(r"^(hexagonal layer|FCC block): ")
LIGGGHTS_ROW = re.compile(r"^(gran hooke tangential history(?: cohesion dembond)?)\s+([\d.]+)\s+([\d.]+)\s*$")
RATIO_ROW = re.compile(
    r"^ratio, (paper start|from the force): median ([\d.]+) \(range ([\d.]+)-([\d.]+)"
    r"(?: over (\d+) rounds)?\); best against best ([\d.]+)"
)
ABI_CALL_ROW = re.compile(r"^abi_calls (ns|instructions) (.+?): (?:old ([\d.]+) )?new ([\d.]+)\s*$")
BUILDS_ROW = re.compile(
    r"^median new/old: elastic 1e5 ([\d.]+), elastic 1e6 ([\d.]+), layer time ([\d.]+)"
)

STARTS = {
    "the paper's Newton-Raphson from u_e": "paper start",
    "the Newton-Raphson from the force": "from the force",
    None: "elastic layer",  # before 2026-12-16 19:45 UTC the layer stayed elastic
}
THREADS = {
    "1 thread": "1 thread",
    "2 threads, parallel bond pass": "2 threads, parallel bond pass",
    "2 threads, default (auto)": "2 threads, default",
}


def parse(text):
    """The headline figures of a speed command's output: (benchmark, figure, value, unit, note)."""
    rows = []
    section = ""
    start = None
    steps_note = ""
    driver_1t = {}
    yade_cpm_1 = None
    last_rounds = None
    lammps_scene = "lammps_layer"
    for line in text.splitlines():
        if line.startswith("## "):
            section = line[3:]
            continue
        m = LAW_ROW.match(line)
        if m:
            law, state, n, ns = m.groups()
            rows.append(("bond_update", f"{law} {state} {bonds_label(n)}", ns, "ns per update", ""))
            continue
        m = FLOOR_ROW.match(line)
        if m and section.startswith("memory floor"):
            rows.append(("memory_floor", f"{bonds_label(m.group(1))} blocks", m.group(2), "ns per block", ""))
            continue
        if section.startswith("Inversion"):
            m = INV_ROW.match(line)
            if m and m.group(1).strip() in INVERSION_METHODS:
                method, ns, err = m.group(1).strip(), m.group(2), m.group(3)
                rows.append(("inversion", method, ns, "ns per call", ""))
                if err != "exact":
                    rows.append(("inversion_error", method, err, "max relative error in kappa", ""))
                continue
        m = LAYER_HEAD.match(line)
        if m:
            start = STARTS.get(m.group(1), m.group(1))
            steps_note = "" if m.group(2) == "2000" else f"{m.group(2)} steps per measurement"
            continue
        m = LAYER_ROW.match(line)
        if m and start is not None:
            rate = rate_m(m.group(2))
            rows.append(("driver_layer", f"{start}, {THREADS[m.group(1)]}", rate, M_RATE, steps_note))
            if m.group(1) == "1 thread":
                driver_1t[start] = float(rate)
            continue
        m = YADE_ROW.match(line)
        if m:
            law = {"cpm": "CPM", "cohfrict": "CohFrict"}[m.group(1)]
            threads = "1 thread" if m.group(2) == "1" else f"{m.group(2)} threads"
            rows.append(("yade_layer", f"{law}, {threads}", m.group(3), M_RATE, ""))
            if m.group(1) == "cpm" and m.group(2) == "1":
                yade_cpm_1 = float(m.group(3))
            continue
        m = LAMMPS_HEAD.match(line)
        if m:
            lammps_scene = "lammps_layer" if m.group(1) == "hexagonal layer" else "lammps_block3d"
            continue
        m = LAMMPS_ROW.match(line)
        if m:
            style = {"dembond": "bond_style dembond",
                     "dembond/base": "bond_style dembond, baseline build"}.get(m.group(1), m.group(1))
            ranks = "1 rank" if m.group(2) == "1" else f"{m.group(2)} ranks"
            rows.append((lammps_scene, f"{style}, {ranks}", m.group(3), M_RATE, ""))
            continue
        m = LIGGGHTS_ROW.match(line)
        if m:
            style = "cohesion dembond" if m.group(1).endswith("dembond") else "hooke/history"
            for ranks, v in (("1 rank", m.group(2)), ("2 ranks", m.group(3))):
                rows.append(("liggghts_block", f"{style}, {ranks}", v, M_RATE, "4096 spheres, 1000 steps"))
            continue
        m = RATIO_ROW.match(line)
        if m:
            start_, med, lo, hi, rounds, best = m.groups()
            rounds = rounds or last_rounds  # older output gave the count on the first line only
            last_rounds = rounds
            note = f"{rounds} rounds interleaved" if rounds else "rounds interleaved"
            unit = "ratio (driver / YADE CPM, 1 thread)"
            for what, v in (("median", med), ("min", lo), ("max", hi), ("best against best", best)):
                rows.append(("driver_vs_yade", f"{start_}, {what}", v, unit, note))
            continue
        m = ABI_CALL_ROW.match(line)
        if m:
            unit, mode, old, new = m.groups()
            note = f"old build's figure {old}" if old else ""
            rows.append(("abi_call", mode, new, f"{unit} per call", note))
            continue
        m = BUILDS_ROW.match(line)
        if m:
            unit = "ratio new/old (time; below 1 is faster)"
            for what, v in zip(("elastic 1e5", "elastic 1e6", "layer time"), m.groups()):
                rows.append(("builds_ab", what, v, unit, "median of interleaved rounds"))
            continue
    if yade_cpm_1:
        for start_ in ("paper start", "from the force"):
            if start_ in driver_1t:
                rows.append((
                    "driver_vs_yade", f"{start_}, one run", f"{driver_1t[start_] / yade_cpm_1:.2f}",
                    "ratio (driver / YADE CPM, 1 thread)",
                    "the driver's and YADE CPM's one-thread figures of one run of scripts/speed.sh",
                ))
    return rows


def git_commit():
    def git(*args):
        return subprocess.run(["git", "-C", ROOT, *args], capture_output=True, text=True).stdout.strip()

    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    # Uncommitted changes to what is measured (results/ is where the figures go, not what they measure).
    if git("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results"):
        commit += "+"
    return commit


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def append(rows, path=HISTORY):
    """Append full rows (dicts with COLUMNS) to the history, with its header if it is new."""
    new = not os.path.exists(path) or os.path.getsize(path) == 0
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        if new:
            w.writeheader()
        w.writerows(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--command", default="", help="the command that produced the figures")
    ap.add_argument("--note", default="", help="added to every row's note")
    ap.add_argument("--date", help="UTC date 'YYYY-MM-DD HH:MM' (default: now)")
    ap.add_argument("--commit", help="default: git rev-parse --short HEAD (+ if modified)")
    ap.add_argument("--cpu", help="default: model name in /proc/cpuinfo")
    ap.add_argument("--file", default=HISTORY, help="the CSV (default: results/speed_history.csv)")
    ap.add_argument("--dry-run", action="store_true", help="print the rows, append nothing")
    a = ap.parse_args()
    date = a.date or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    commit = a.commit or git_commit()
    cpu = a.cpu or cpu_model()
    rows = []
    for bench, figure, value, unit, note in parse(sys.stdin.read()):
        note = "; ".join(x for x in (note, a.note) if x)
        rows.append(dict(zip(COLUMNS, (date, commit, cpu, bench, figure, value, unit, a.command, note))))
    if not rows:
        print("speed_record.py: no figures recognized in the input; nothing appended", file=sys.stderr)
        sys.exit(1)
    if a.dry_run:
        w = csv.DictWriter(sys.stdout, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        return
    append(rows, a.file)
    print(f"appended {len(rows)} rows to {os.path.relpath(a.file)}", file=sys.stderr)


if __name__ == "__main__":
    main()
