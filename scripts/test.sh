#!/usr/bin/env bash
# The project's test command (README, .ci/run): formatting, lints, then every test in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --check
cargo clippy --release --all-targets -- -D warnings
cargo test --release
bash scripts/sanitize.sh --quick
