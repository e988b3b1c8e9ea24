#!/usr/bin/env bash
# The driver against YADE CPM on one thread, interleaved (issue 6's ≥ 10× target): ROUNDS rounds,
# each one run of the bundled driver's side-by-side layer on one thread (both starts of the
# inversion, best of 3 inside the bench) and then one YADE CPM run of the same scene with -j1.
# The machine is shared and its speed drifts over minutes; interleaving puts each pair under
# about the same load, so the ratio of a round is fairer than one of two figures taken minutes
# apart. Prints each round's figures and ratios, then the median and the range of the ratios
# and the ratio of the best figures. Prints figures; no assertions. About 40 s per round.
# --out DIR also writes the output to DIR/ratio.txt; --record appends the ratios to
# results/speed_history.csv (the one record of speed over time; scripts/speed_record.py).
#   bash scripts/speed_ratio.sh [ROUNDS] [--out DIR] [--record]   # default 5 rounds
#   bash scripts/speed_ratio.sh 7 --out results/speed --record
set -euo pipefail
invocation="bash scripts/speed_ratio.sh${*:+ $*}"
rounds=5
out=""
record=""
while [ $# -gt 0 ]; do
    case "$1" in
        --out) out="$(realpath -m "${2:?--out needs a folder}")"; shift 2 ;;  # relative to where it was called from
        --record) record=1; shift ;;
        [0-9]*) rounds="$1"; shift ;;
        *) echo "usage: bash scripts/speed_ratio.sh [ROUNDS] [--out DIR] [--record]" >&2; exit 2 ;;
    esac
done
cd "$(dirname "$0")/.."
started_utc="$(date -u '+%Y-%m-%d %H:%M')"
if [ -n "$out" ]; then
    mkdir -p "$out"
    exec > >(tee "$out/ratio.txt")
fi
bash hosts/yade/install.sh >/dev/null
bench="$(cargo bench --no-run --bench driver 2>&1 | sed -nE 's/.*\((target\/[^)]*driver-[^)]*)\).*/\1/p' | tail -1)"
[ -x "$bench" ] || { echo "speed_ratio.sh: driver bench executable not found" >&2; exit 1; }
echo "# driver against YADE CPM, one thread, interleaved: $started_utc UTC, $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
printf '%-6s %12s %12s %12s %9s %9s %s\n' round "paper M/s" "force M/s" "YADE M/s" "x paper" "x force" load
rows=()
for r in $(seq "$rounds"); do
    ours="$(DEMBOND_BENCH_THREADS=1 DEMBOND_BENCH_LAYER_ONLY=1 "$bench" | awk '/^1 thread/ {print $4}')"
    paper="$(echo "$ours" | sed -n 1p)"
    force="$(echo "$ours" | sed -n 2p)"
    yade_line="$(yade -n -j1 -x hosts/yade/bench/tension_layer.py cpm 2000 2>&1 | grep '^RESULT')"
    yade_rate="$(echo "$yade_line" | sed -E 's/.*particle_steps_per_s=([^ ]+).*/\1/')"
    row="$(awk -v p="$paper" -v f="$force" -v y="$yade_rate" -v r="$r" -v l="$(cut -d' ' -f1 /proc/loadavg)" \
        'BEGIN{printf "%-6s %12.3f %12.3f %12.3f %9.2f %9.2f %s", r, p/1e6, f/1e6, y/1e6, p/y, f/y, l}')"
    echo "$row"
    rows+=("$row")
done
summary="$(printf '%s\n' "${rows[@]}" | awk '
    { p[NR]=$2; f[NR]=$3; y[NR]=$4; xp[NR]=$5; xf[NR]=$6
      if ($2>bp) bp=$2; if ($3>bf) bf=$3; if ($4>by) by=$4 }
    function median(a, n,   i, j, t) {
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] < a[i]) { t=a[i]; a[i]=a[j]; a[j]=t }
        return n % 2 ? a[(n+1)/2] : (a[n/2] + a[n/2+1]) / 2
    }
    END {
        n = NR
        mp = median(xp, n); lo_p = xp[1]; hi_p = xp[n]
        mf = median(xf, n); lo_f = xf[1]; hi_f = xf[n]
        printf "ratio, paper start: median %.2f (range %.2f-%.2f over %d rounds); best against best %.2f (%.3f / %.3f M)\n", mp, lo_p, hi_p, n, bp/by, bp, by
        printf "ratio, from the force: median %.2f (range %.2f-%.2f over %d rounds); best against best %.2f (%.3f / %.3f M)\n", mf, lo_f, hi_f, n, bf/by, bf, by
    }')"
echo "$summary"
if [ -n "$record" ]; then
    echo "$summary" | python3 scripts/speed_record.py --command "$invocation" --date "$started_utc" >&2
fi
