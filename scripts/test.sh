#!/usr/bin/env bash
# The project's test command (README, .ci/run): formatting, lints, the API docs, then every test in release mode,
# then the hosts and cross-checks against other DEM codes. It installs what those need first
# (scripts/install_test_deps.sh: a C/C++ compiler, cmake, pkg-config, YADE and LIGGGHTS from
# Debian; the LAMMPS wheel and MPICH from PyPI into a venv under target/; a few minutes the first time,
# nothing when present), so it passes on a fresh machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_test_deps.sh
cargo fmt --check
cargo clippy --release --all-targets -- -D warnings
python3 scripts/long_functions.py   # no function over 100 lines
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --quiet   # the API docs build without broken links
cargo test --release
bash scripts/check_install.sh  # install into a temporary prefix; CMake and pkg-config consumers
bash hosts/yade/check.sh       # YADE cross-checks (hosts/yade/README.md); YADE missing fails
bash hosts/lammps/check.sh     # the LAMMPS plugin host and BPM check (hosts/lammps/README.md)
bash hosts/liggghts/check.sh   # the LIGGGHTS cohesion-model plugin host (hosts/liggghts/README.md)
bash scripts/sanitize.sh --quick
