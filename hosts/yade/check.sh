#!/usr/bin/env bash
# YADE cross-checks of issue 5: every comparison in hosts/yade/compare.py, against YADE's own
# CpmMat (damLaw 1 and 0) and fragile CohFrictMat laws. YADE missing is a failure, not a skip
# (hosts/yade/install.sh installs it). Builds libdembond.so into ${CARGO_TARGET_DIR:-<repo>/target}
# if it is missing or older than its sources. Prints a final line "N passed, M failed"; exits non-zero on any failure.
#   bash hosts/yade/check.sh            # CARGO_TARGET_DIR, YADE (the yade command) are honoured
set -uo pipefail
export PYTHONDONTWRITEBYTECODE=1
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
release="${CARGO_TARGET_DIR:-$repo/target}/release"
yade_cmd="${YADE:-yade}"
python="${PYTHON:-/usr/bin/python3}"
[ -x "$python" ] || python="$(command -v python3)"
passed=0
failed=0

# Build when the library is missing or older than its sources (a stale library would fail the
# ABI check of dembond_ctypes.py).
if [ ! -f "$release/libdembond.so" ] || [ -n "$(find "$repo/src" "$repo/Cargo.toml" "$repo/build.rs" \
        -newer "$release/libdembond.so" -print -quit 2>/dev/null)" ]; then
    echo "check.sh: building libdembond.so into $release"
    (cd "$repo" && cargo build --release --lib) || { echo "FAIL  cargo build"; failed=$((failed + 1)); }
fi

if ! command -v "$yade_cmd" >/dev/null 2>&1; then
    echo "FAIL  yade: '$yade_cmd' not found (run hosts/yade/install.sh)"
    failed=$((failed + 1))
elif [ -f "$release/libdembond.so" ]; then
    out="$(mktemp)"
    "$python" "$here/compare.py" --yade "$yade_cmd" --json "${YADE_CHECK_JSON:-$out.json}" 2>&1 | tee "$out"
    line="$(grep -E '^compare.py: [0-9]+ passed, [0-9]+ failed$' "$out" | tail -1)"
    if [ -z "$line" ]; then
        echo "FAIL  compare.py did not finish"
        failed=$((failed + 1))
    else
        p="$(echo "$line" | sed -E 's/^compare.py: ([0-9]+) passed.*/\1/')"
        f="$(echo "$line" | sed -E 's/.* ([0-9]+) failed$/\1/')"
        passed=$((passed + p))
        failed=$((failed + f))
    fi
    rm -f "$out" "$out.json"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
