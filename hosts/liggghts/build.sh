#!/usr/bin/env bash
# Build libdembond.so and the LIGGGHTS plugin libdembond_liggghts.so against Debian's LIGGGHTS
# headers (/usr/include/liggghts), the generated style headers and OpenMPI (Debian's LIGGGHTS is
# built with it). Linked to libliggghts.so and libdembond.so, with an rpath to the latter.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
[ -f "$STYLEDIR/style_contact_model.h" ] || { echo "build.sh: no style headers in $STYLEDIR (run hosts/liggghts/install.sh)" >&2; exit 1; }
# Always ask cargo (a no-op when up to date): a stale libdembond.so would fail the ABI check.
(cd "$REPO" && CARGO_TARGET_DIR="$TARGET" cargo build --release --lib -p dembond --quiet)
CXX="${MPICXX:-mpicxx.openmpi}"
command -v "$CXX" >/dev/null || { echo "build.sh: no $CXX (apt-get install libopenmpi-dev)" >&2; exit 1; }
mkdir -p "$BUILD"
SRC="$HERE/src"
NEWEST=$(ls -t "$SRC"/*.cpp "$SRC"/*.h "$REPO/include/dembond.h" "$LIBDIR/libdembond.so" "$HERE/build.sh" | head -1)
if [ -f "$PLUGIN" ] && [ "$PLUGIN" -nt "$NEWEST" ]; then
  echo "plugin up to date: $PLUGIN"
  exit 0
fi
# fix_insert_stream.h: pair_gran_base.h uses FixInsertStream without including it. No
# superquadric or non-spherical flags: the binary is built without them (struct layouts).
nice -n 5 "$CXX" -std=c++11 -O2 -g -fPIC -shared -ffp-contract=off \
  -Wall -Wno-unused-parameter -Wno-unused-variable -Wno-unused-but-set-variable -Wno-sign-compare -Wno-deprecated-copy -Wno-class-memaccess -Wno-maybe-uninitialized \
  -include fix_insert_stream.h \
  -isystem /usr/include/liggghts -isystem "$STYLEDIR" -I"$REPO/include" \
  "$SRC"/*.cpp -o "$PLUGIN.tmp" \
  -Wl,--no-as-needed -lliggghts -L"$LIBDIR" -ldembond -Wl,-rpath,"$LIBDIR"
mv "$PLUGIN.tmp" "$PLUGIN"
echo "built $PLUGIN"
