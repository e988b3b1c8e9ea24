#!/usr/bin/env bash
# Install what the test command needs beyond cargo, where it is missing: rustfmt and clippy, a C/C++
# compiler (the C examples, the LAMMPS plugin), cmake and pkg-config (the install check's two
# consumers), YADE from Debian (hosts/yade/install.sh) and LIGGGHTS 3.8 from Debian with its
# source's generated style headers (hosts/liggghts/install.sh). Idempotent; needs root (or sudo) and
# the network only when something is missing. The LAMMPS wheel goes into a venv under target/
# when hosts/lammps/check.sh first runs.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=()
for pair in cc:gcc g++:g++ cmake:cmake pkg-config:pkg-config; do
  command -v "${pair%%:*}" >/dev/null 2>&1 || missing+=("${pair##*:}")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  echo "install_test_deps: installing ${missing[*]}"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q "${missing[@]}"
fi
if command -v rustup >/dev/null 2>&1; then   # cargo fmt and clippy
  rustup component add clippy rustfmt >/dev/null 2>&1 || true
fi
bash hosts/yade/install.sh
bash hosts/liggghts/install.sh
