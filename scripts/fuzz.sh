#!/usr/bin/env bash
# Fuzz the C entry points for a bounded time (default 60 s): `bash scripts/fuzz.sh [SECONDS]`.
# Needs cargo-fuzz (`cargo install cargo-fuzz`) and a nightly toolchain for libFuzzer's sanitizer
# flags; prints how long it ran and how many executions it made. Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
toolchain=+nightly
rustup toolchain list | grep -q nightly || toolchain=""
mkdir -p target/fuzz
cargo $toolchain fuzz run abi --fuzz-dir fuzz -- -max_total_time="$seconds" 2>&1 | tee target/fuzz/abi.log | tail -n 5
grep -E "^Done [0-9]+ runs in [0-9]+ second" target/fuzz/abi.log
