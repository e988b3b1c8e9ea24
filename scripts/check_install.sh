#!/usr/bin/env bash
# Check scripts/install.sh end to end: install into a fresh temporary prefix, then build and run
# the two C++ consumers against that prefix only (c_examples/cmake_consumer through the CMake
# package, c_examples/pkgconfig_consumer through pkg-config; each shared and static), check the
# soname, that no debug info and no symbol of the CLI/engine dependencies are shipped, and print
# the sizes. Needs cargo, a C++ compiler, cmake, pkg-config and binutils. Fails on any problem.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
for tool in cargo c++ cmake pkg-config readelf nm objdump strip; do
  command -v "$tool" >/dev/null 2>&1 || { echo "check_install: $tool is missing" >&2; exit 1; }
done
fail() { echo "check_install: FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/dembond-check-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"

bash scripts/install.sh --prefix "$prefix"
lib="$prefix/lib"

# The soname: libdembond.so.N, N = DEMBOND_ABI_VERSION of the ffi module (build.rs) and of the installed header.
ffi=src/ffi/mod.rs; [ -f "$ffi" ] || ffi=src/ffi.rs
abi=$(sed -n 's/^pub const DEMBOND_ABI_VERSION: u32 = \([0-9_]*\);.*/\1/p' "$ffi" | tr -d _)
[ -n "$abi" ] || fail "no DEMBOND_ABI_VERSION in $ffi"
[ -f "$lib/libdembond.so.$abi.0.0" ] && [ ! -L "$lib/libdembond.so.$abi.0.0" ] || fail "no $lib/libdembond.so.$abi.0.0"
[ "$(readlink "$lib/libdembond.so.$abi")" = "libdembond.so.$abi.0.0" ] || fail "libdembond.so.$abi is not a link to libdembond.so.$abi.0.0"
[ "$(readlink "$lib/libdembond.so")" = "libdembond.so.$abi" ] || fail "libdembond.so is not a link to libdembond.so.$abi"
soname=$(readelf -d "$lib/libdembond.so.$abi.0.0" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')
[ "$soname" = "libdembond.so.$abi" ] || fail "soname is '$soname', not libdembond.so.$abi"
grep -q "^#define DEMBOND_ABI_VERSION $abi\$" "$prefix/include/dembond.h" || fail "the installed header is not ABI $abi"
echo "check_install: soname $soname (DEMBOND_ABI_VERSION $abi)"

# Stripped, and none of the members' dependencies inside (demangled names).
for f in "$lib/libdembond.so.$abi.0.0" "$lib/libdembond.a"; do
  ! objdump -h "$f" | grep -q ' \.debug_' || fail "$f has .debug_* sections"
done
forbidden='serde|toml|plotters|rayon|indicatif|clap'
so_syms=$(nm -D -C --defined-only "$lib/libdembond.so.$abi.0.0")
a_syms=$(nm -C "$lib/libdembond.a" 2>/dev/null)
grep -q ' T dembond_bond_create$' <<<"$so_syms" || fail "the .so does not export dembond_bond_create"
grep -q ' T dembond_bond_create$' <<<"$a_syms" || fail "the .a does not define dembond_bond_create"
if hits=$(printf '%s\n%s\n' "$so_syms" "$a_syms" | grep -iE "$forbidden"); then
  fail "symbols of $forbidden in the installed libraries:"$'\n'"$(head -5 <<<"$hits")"
fi
echo "check_install: nm: no symbol matches /$forbidden/i in the .so ($(wc -l <<<"$so_syms") exported) or the .a ($(wc -l <<<"$a_syms") symbols)"

# The CMake version rule (dembondConfigVersion.cmake): the installed version or a newer one with
# the same leftmost non-zero component.
version=$(sed -n 's/^Version: //p' "$lib/pkgconfig/dembond.pc")
ver_check() {  # ver_check REQUEST EXPECTED; REQUEST is V or MIN...MAX
  local want=$1 defs=()
  if [[ $want == *...* ]]; then
    defs=(-DPACKAGE_FIND_VERSION_RANGE="$want" -DPACKAGE_FIND_VERSION_RANGE_MIN=INCLUDE
          -DPACKAGE_FIND_VERSION_RANGE_MAX=INCLUDE -DPACKAGE_FIND_VERSION_MIN="${want%%...*}"
          -DPACKAGE_FIND_VERSION_MAX="${want##*...}")
    want=${want%%...*}
  fi
  local major=${want%%.*} minor=${want#*.}
  minor=${minor%%.*}
  printf '%s\n' "include(\"$lib/cmake/dembond/dembondConfigVersion.cmake\")" \
    'message("${PACKAGE_VERSION_COMPATIBLE}")' > "$tmp/version_check.cmake"
  local got
  got=$(cmake -DPACKAGE_FIND_VERSION="$want" -DPACKAGE_FIND_VERSION_MAJOR="$major" \
          -DPACKAGE_FIND_VERSION_MINOR="$minor" "${defs[@]}" -P "$tmp/version_check.cmake" 2>&1)
  [ "$got" = "$2" ] || fail "find_package(dembond $1) against $version: compatible '$got', expected $2"
}
IFS=. read -r vmaj vmin vpat <<<"$version"
ver_check "$vmaj.$vmin" TRUE
ver_check "$version" TRUE
ver_check "$vmaj.$((vmin + 1))" FALSE
ver_check "$((vmaj + 1)).0" FALSE
if [ "$vmaj" = 0 ] && [ "$vmin" -gt 0 ]; then ver_check "0.$((vmin - 1))" FALSE; fi
ver_check "$vmaj.$vmin...$((vmaj + 1)).0" TRUE
ver_check "$vmaj.$((vmin + 1))...$((vmaj + 1)).0" FALSE
echo "check_install: CMake version rule for $version: $vmaj.$vmin ok, $vmaj.$((vmin + 1)) and $((vmaj + 1)).0 refused"

# The consumers, copied out of the tree so that nothing but the prefix can be found.
cp -r c_examples/cmake_consumer c_examples/pkgconfig_consumer "$tmp/"
needs_dembond() { readelf -d "$1" | grep -q "NEEDED.*\[libdembond\.so\.$abi\]"; }
run_clean() { env -u LD_LIBRARY_PATH "$1" || fail "$1 exited $?"; }

echo "check_install: CMake consumer, dembond::dembond (shared):"
cmake -S "$tmp/cmake_consumer" -B "$tmp/cmake-shared" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$tmp/cmake-shared" >/dev/null
needs_dembond "$tmp/cmake-shared/consumer" || fail "the CMake shared consumer does not need libdembond.so.$abi"
run_clean "$tmp/cmake-shared/consumer"

export PKG_CONFIG_PATH="$lib/pkgconfig"
cxx=(c++ -std=c++17 -Wall -Wextra -Werror)
libdir=$(pkg-config --variable=libdir dembond)
echo "check_install: pkg-config consumer, shared with rpath:"
# shellcheck disable=SC2046
"${cxx[@]}" $(pkg-config --cflags dembond) "$tmp/pkgconfig_consumer/main.cpp" -o "$tmp/pc-shared" \
  $(pkg-config --libs dembond) -Wl,-rpath,"$libdir"
needs_dembond "$tmp/pc-shared" || fail "the pkg-config shared consumer does not need libdembond.so.$abi"
run_clean "$tmp/pc-shared"

echo "check_install: pkg-config consumer, static (libdembond.a + pkg-config --static):"
# The archive by path: -ldembond alone would pick the .so; --as-needed drops it then.
# shellcheck disable=SC2046
"${cxx[@]}" $(pkg-config --cflags dembond) "$tmp/pkgconfig_consumer/main.cpp" -o "$tmp/pc-static" \
  "$libdir/libdembond.a" -Wl,--as-needed $(pkg-config --static --libs dembond)
! needs_dembond "$tmp/pc-static" || fail "the static pkg-config consumer needs libdembond.so"
run_clean "$tmp/pc-static"

# Relocated: the CMake package finds its prefix from its own place.
mv "$prefix" "$tmp/moved"
echo "check_install: CMake consumer, dembond::dembond_static, prefix moved after install:"
cmake -S "$tmp/cmake_consumer" -B "$tmp/cmake-static" -DCMAKE_PREFIX_PATH="$tmp/moved" -DDEMBOND_STATIC=ON >/dev/null
cmake --build "$tmp/cmake-static" >/dev/null
! needs_dembond "$tmp/cmake-static/consumer" || fail "the CMake static consumer needs libdembond.so"
run_clean "$tmp/cmake-static/consumer"
echo "check_install: CMake consumer, dembond::dembond (shared), prefix moved after install:"
cmake -S "$tmp/cmake_consumer" -B "$tmp/cmake-moved" -DCMAKE_PREFIX_PATH="$tmp/moved" >/dev/null
cmake --build "$tmp/cmake-moved" >/dev/null
run_clean "$tmp/cmake-moved/consumer"

target=$(cargo metadata --no-deps --format-version 1 | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
so_size=$(stat -c %s "$tmp/moved/lib/libdembond.so.$abi.0.0")
a_built=$(stat -c %s "$target/release/libdembond.a")
a_size=$(stat -c %s "$tmp/moved/lib/libdembond.a")
echo "check_install: libdembond.so.$abi.0.0 $so_size bytes stripped (release build $(stat -c %s "$target/release/libdembond.so"));" \
     "libdembond.a $a_size bytes stripped of debug info ($a_built before)"
max=${DEMBOND_SO_MAX_BYTES:-1000000}
[ "$so_size" -lt "$max" ] || fail "the stripped .so is $so_size bytes, over the aim of $max (DEMBOND_SO_MAX_BYTES)"
echo "check_install: OK"
