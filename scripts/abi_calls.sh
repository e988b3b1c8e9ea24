#!/usr/bin/env bash
# The C ABI's cost per call (benches/abi_calls.c): each single-bond entry, the projection, the
# fused projection and update, and the batches per bond, over exponential bonds held elastic or
# softening, as a host pays it calling once per bond and step. Of the working tree's library and,
# given OLD, of revision OLD's, side by side in one process (interleaved rounds, the best of
# each): wall ns per call, then, where valgrind is installed, instructions per call under
# callgrind (exact and the same from run to run, unlike the shared machine's times). Prints
# figures; no assertions. About two minutes. With --record, the figures are appended to
# results/speed_history.csv (scripts/speed_record.py) under the working tree's commit.
#   bash scripts/abi_calls.sh [OLD] [--rounds N] [--record]    # e.g. ... 46c77de --record
set -euo pipefail
invocation="bash scripts/abi_calls.sh${*:+ $*}"
cd "$(dirname "$0")/.."
old_rev="" rounds=5 record=""
while [ $# -gt 0 ]; do
    case "$1" in
        --record) record=1 ;;
        --rounds) rounds="$2"; shift ;;
        *) old_rev="$1" ;;
    esac
    shift
done
out=target/abi_calls
mkdir -p "$out/new"
cargo build --release --lib -p dembond 2>&1 | tail -1 >&2
cp target/release/libdembond.so "$out/new/libdembond.so"
libs=()
if [ -n "$old_rev" ]; then
    # Outside the workspace (a tree inside it would be taken for one of its members).
    old_dir="${TMPDIR:-/tmp}/dembond_speed_builds/$(git rev-parse --short "$old_rev")"
    [ -d "$old_dir" ] || git worktree add --detach "$old_dir" "$old_rev" >/dev/null
    (cd "$old_dir" && cargo build --release --lib -p dembond 2>&1 | tail -1) >&2
    mkdir -p "$out/old"
    cp "$old_dir/target/release/libdembond.so" "$out/old/libdembond.so"
    libs+=("$PWD/$out/old/libdembond.so")
fi
libs+=("$PWD/$out/new/libdembond.so")
cc -O2 benches/abi_calls.c -Iinclude -ldl -o "$out/abi_calls"
old_label="${old_rev:+$(git rev-parse --short "$old_rev")}"
echo "# abi_calls: ${old_label:+$old_label (old) against }the working tree at $(git rev-parse --short HEAD) (new), $(date -u '+%Y-%m-%d %H:%M') UTC, $(nproc) cores"
# Columns of the bench's table: mode, one per library, the ratio (two libraries).
table() { # FILE UNIT: the bench's table as "abi_calls UNIT MODE: old X new Y" lines
    awk -v unit="$2" -v two="${old_rev:+1}" '
        /^# / || /^mode / { next }
        {
            n = NF; ratio = two ? 1 : 0
            newv = $(n - ratio); oldv = two ? $(n - 2) : ""
            mode = $1; for (i = 2; i <= n - ratio - (two ? 2 : 1); i++) mode = mode " " $i
            if (newv == "n/a") next
            if (two && oldv != "n/a") printf "abi_calls %s %s: old %s new %s\n", unit, mode, oldv, newv
            else printf "abi_calls %s %s: new %s\n", unit, mode, newv
        }' "$1"
}
"$out/abi_calls" -r "$rounds" "${libs[@]}" | tee "$out/wall.txt" >&2
lines="$(table "$out/wall.txt" ns)"
if command -v valgrind >/dev/null; then
    rm -rf "$out/callgrind" && mkdir -p "$out/callgrind"
    (cd "$out/callgrind" && valgrind --tool=callgrind -q --callgrind-out-file=cg.out \
        "../abi_calls" -n 1000 -s 10 -r 1 "${libs[@]}" > /dev/null)
    # Each mode's loop is one dump: Ir over its 10,000 calls (lib0 = the first library given).
    for f in "$out"/callgrind/cg.out.*; do
        trigger="$(sed -n 's/^desc: Trigger: Client Request: //p' "$f")"
        ir="$(awk '/^summary:/ {print $2}' "$f")"
        echo "$trigger|$ir"
    done | awk -F'|' -v two="${old_rev:+1}" '
        { lib = substr($1, 4, 1); mode = substr($1, 6); ir[mode, lib] = $2 / 10000; modes[mode] = 1 }
        END {
            for (m in modes) {
                if (two) { o = ir[m, 0]; n = ir[m, 1] } else { o = ""; n = ir[m, 0] }
                if (n < 1) continue  # the library lacks the entry
                if (two && o >= 1) printf "abi_calls instructions %s: old %.1f new %.1f\n", m, o, n
                else printf "abi_calls instructions %s: new %.1f\n", m, n
            }
        }' | sort > "$out/instructions.txt"
    lines="$lines"$'\n'"$(cat "$out/instructions.txt")"
else
    echo "abi_calls.sh: valgrind not installed: no instruction counts" >&2
fi
echo "$lines"
if [ -n "$record" ]; then
    echo "$lines" | python3 scripts/speed_record.py --command "$invocation" \
        --note "${old_label:+old $old_label; }new the working tree; best of $rounds rounds"
fi
