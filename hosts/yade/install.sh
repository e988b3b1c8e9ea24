#!/usr/bin/env bash
# Install YADE (Debian package `yade`, 2023.02a on bookworm) if it is missing. Idempotent.
# Needs root (or sudo) and network access to the Debian mirror; about a minute.
set -euo pipefail
if command -v yade >/dev/null 2>&1; then
    echo "install.sh: yade already installed: $(command -v yade) ($(dpkg-query -W -f='${Version}' yade 2>/dev/null || echo '?'))"
    exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q yade python3-numpy
command -v yade >/dev/null 2>&1 || { echo "install.sh: yade still not on PATH" >&2; exit 1; }
echo "install.sh: installed yade $(dpkg-query -W -f='${Version}' yade)"
