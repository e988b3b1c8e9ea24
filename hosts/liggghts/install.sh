#!/usr/bin/env bash
# Install Debian's LIGGGHTS-PUBLIC 3.8 (liggghts, libliggghts-dev, OpenMPI's compiler wrapper) and
# its source (apt-get source, through a deb-src entry), then generate the style_*.h headers that
# the -dev package lacks (`sh Make.sh style` and `sh Make.sh models` in its src) into
# ${CARGO_TARGET_DIR:-target}/hosts/liggghts-src/style. Idempotent; root (or sudo) and the
# network only when something is missing.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
if ! [ -x "$LIGGGHTS" ] || ! [ -f /usr/include/liggghts/pair_gran_base.h ] || ! [ -f /usr/lib/x86_64-linux-gnu/openmpi/include/mpi.h ] \
   || ! command -v dpkg-source >/dev/null 2>&1; then
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends liggghts libliggghts-dev libopenmpi-dev openmpi-bin dpkg-dev xz-utils g++
fi
[ -x "$LIGGGHTS" ] || { echo "install.sh: $LIGGGHTS missing after install" >&2; exit 1; }
if [ -f "$STYLEDIR/style_contact_model.h" ] && [ -f "$STYLEDIR/.done" ]; then
  echo "liggghts $(dpkg-query -W -f='${Version}' liggghts) and its style headers already in $STYLEDIR"
  exit 0
fi
VERSION=$(dpkg-query -W -f='${source:Version}' liggghts)
UPSTREAM=${VERSION%-*}
mkdir -p "$SRCDIR"
cd "$SRCDIR"
ORIG="liggghts_${UPSTREAM}.orig.tar.xz"
if ! [ -f "$ORIG" ]; then
  if ! apt-cache showsrc liggghts >/dev/null 2>&1 || [ -z "$(apt-cache showsrc liggghts 2>/dev/null)" ]; then
    CODENAME=$(. /etc/os-release && echo "$VERSION_CODENAME")
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      "$CODENAME" | $SUDO tee /etc/apt/sources.list.d/dembond-liggghts-src.sources >/dev/null
    $SUDO apt-get update -q
  fi
  # Only the upstream tarball is needed (the style headers come from its src); a mirror that lacks
  # the Debian diff makes apt-get source fail after fetching it, which is tolerated here.
  apt-get source --download-only "liggghts=$VERSION" || true
  [ -f "$ORIG" ] || { echo "install.sh: $ORIG not downloaded (deb-src entry?)" >&2; exit 1; }
  want=$(apt-cache showsrc liggghts 2>/dev/null | awk -v f="$ORIG" '/^Checksums-Sha256:/{s=1;next} /^[^ ]/{s=0} s && $3==f {print $1; exit}')
  have=$(sha256sum "$ORIG" | cut -d' ' -f1)
  [ -z "$want" ] || [ "$want" = "$have" ] || { echo "install.sh: $ORIG checksum mismatch" >&2; rm -f "$ORIG"; exit 1; }
fi
rm -rf upstream && mkdir upstream && tar -xJf "$ORIG" -C upstream --strip-components=1
(cd upstream/src && sh Make.sh style >/dev/null && sh Make.sh models >/dev/null)
rm -rf "$STYLEDIR" && mkdir -p "$STYLEDIR"
cp upstream/src/style_*.h "$STYLEDIR/"
# The -dev package's headers are the ones the binary was built from; the tarball's must match.
for h in pair_gran_base.h contact_models.h cohesion_model_base.h contact_interface.h; do
  cmp -s "upstream/src/$h" "/usr/include/liggghts/$h" || { echo "install.sh: $h differs from /usr/include/liggghts" >&2; exit 1; }
done
rm -rf upstream
touch "$STYLEDIR/.done"
echo "installed liggghts $VERSION; style headers in $STYLEDIR"
