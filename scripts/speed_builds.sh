#!/usr/bin/env bash
# Two builds of dembond side by side: the batched elastic update (laws bench, the batched Rust
# entry, 1e5 and 1e6 bonds) and the driver's throughput (the side-by-side layer, one thread, the
# paper's start of the inversion), of revision OLD and of the working tree, in ROUNDS interleaved
# rounds. The machine is shared and its speed drifts over minutes: interleaving puts each pair
# under about the same load, so each round's ratio is fairer than two figures taken apart. Prints
# each round's figures and new/old ratios (below 1 is faster), then their medians. Prints figures;
# no assertions. About a minute per round once both are built. With --record, the medians are
# appended to results/speed_history.csv (the one record of speed over time; scripts/speed_record.py),
# under the working tree's commit (a trailing + when it has uncommitted changes).
#   bash scripts/speed_builds.sh OLD [ROUNDS] [--record]   # e.g. ... 517f09f 7 --record
set -euo pipefail
invocation="bash scripts/speed_builds.sh${*:+ $*}"
cd "$(dirname "$0")/.."
old_rev=""
rounds=5
record=""
for arg in "$@"; do
    case "$arg" in
        --record) record=1 ;;
        *) if [ -z "$old_rev" ]; then old_rev="$arg"; else rounds="$arg"; fi ;;
    esac
done
[ -n "$old_rev" ] || { echo "usage: bash scripts/speed_builds.sh OLD_REVISION [ROUNDS] [--record]" >&2; exit 2; }
# Outside the workspace (a tree inside it would be taken for one of its members).
old_dir="${TMPDIR:-/tmp}/dembond_speed_builds/$(git rev-parse --short "$old_rev")"
if [ ! -d "$old_dir" ]; then
    git worktree add --detach "$old_dir" "$old_rev" >/dev/null
fi
bench_exe() { # DIR BENCH PACKAGE: the bench executable of the tree in DIR, relative to DIR
    # shellcheck disable=SC2086
    (cd "$1" && cargo bench --no-run --bench "$2" $3 2>&1) |
        sed -nE "s/.*\((target[^)]*$2-[0-9a-f]+)\).*/\1/p" | tail -1
}
new_pkg="-p dembond-engine"
old_pkg=""
[ -f "$old_dir/crates/engine/Cargo.toml" ] && old_pkg="-p dembond-engine"
laws_old="$old_dir/$(bench_exe "$old_dir" laws "")"
laws_new="$PWD/$(bench_exe . laws "-p dembond")"
driver_old="$old_dir/$(bench_exe "$old_dir" driver "$old_pkg")"
driver_new="$PWD/$(bench_exe . driver "$new_pkg")"
for exe in "$laws_old" "$laws_new" "$driver_old" "$driver_new"; do
    [ -x "$exe" ] || { echo "speed_builds.sh: bench executable $exe not found" >&2; exit 1; }
done
elastic() { # EXE: ns per batched elastic update at 1e5 and 1e6 bonds
    DEMBOND_BENCH_FILTER="exponential_softening/paper_newton elastic api::update_batch" "$1" |
        awk '$2 == "elastic" && $4 == "api::update_batch" {printf "%s ", $5}'
}
layer() { # EXE: particle-steps/s of the layer, one thread, the paper's start
    DEMBOND_BENCH_THREADS=1 DEMBOND_BENCH_LAYER_ONLY=1 "$1" | awk '/^1 thread/ {print $4; exit}'
}
started_utc="$(date -u '+%Y-%m-%d %H:%M')"   # once both are built
echo "# $(git rev-parse --short "$old_rev") (old) against the working tree at $(git rev-parse --short HEAD) (new): $started_utc UTC, $(nproc) cores"
printf '%-6s %10s %10s %10s %10s %8s %8s %12s %12s %8s\n' round "old 1e5" "new 1e5" "old 1e6" "new 1e6" "x 1e5" "x 1e6" "old M/s" "new M/s" "x layer"
rows=()
for r in $(seq "$rounds"); do
    read -r o5 o6 <<< "$(elastic "$laws_old")"
    read -r n5 n6 <<< "$(elastic "$laws_new")"
    lo="$(layer "$driver_old")"
    ln="$(layer "$driver_new")"
    row="$(awk -v r="$r" -v o5="$o5" -v n5="$n5" -v o6="$o6" -v n6="$n6" -v lo="$lo" -v ln="$ln" \
        'BEGIN{printf "%-6s %10.2f %10.2f %10.2f %10.2f %8.3f %8.3f %12.3f %12.3f %8.3f", r, o5, n5, o6, n6, n5/o5, n6/o6, lo/1e6, ln/1e6, lo/ln}')"
    echo "$row"
    rows+=("$row")
done
printf '%s\n' "${rows[@]}" | awk '
    function median(a, n,   i, j, t) {
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] < a[i]) { t=a[i]; a[i]=a[j]; a[j]=t }
        return n % 2 ? a[(n+1)/2] : (a[n/2] + a[n/2+1]) / 2
    }
    { x5[NR]=$6; x6[NR]=$7; xl[NR]=$10 }
    END { printf "median new/old: elastic 1e5 %.3f, elastic 1e6 %.3f, layer time %.3f (below 1 is faster)\n", median(x5, NR), median(x6, NR), median(xl, NR) }' | tee /dev/stderr |
    if [ -n "$record" ]; then
        python3 scripts/speed_record.py --command "$invocation" --date "$started_utc" \
            --note "old $(git rev-parse --short "$old_rev"); new the working tree; $rounds rounds"
    else
        cat > /dev/null
    fi
