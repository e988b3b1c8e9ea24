#!/usr/bin/env bash
# Install the dembond C library for C/C++ integrators, after cargo-c's conventions:
#   PREFIX/lib/libdembond.so.N.0.0 (+ libdembond.so.N, libdembond.so links; N = DEMBOND_ABI_VERSION)
#   PREFIX/lib/libdembond.a, PREFIX/include/dembond.h, PREFIX/lib/pkgconfig/dembond.pc,
#   PREFIX/lib/cmake/dembond/dembond{Config,ConfigVersion}.cmake (targets dembond::dembond and
#   dembond::dembond_static; relocatable).
# Builds only the root package; the libraries are stripped unless --debug. Linux (ELF) only.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: bash scripts/install.sh --prefix DIR [--debug]
  --prefix DIR   install into DIR/lib, DIR/include (also --prefix=DIR; required)
  --debug        build with the `profiling` profile (line tables) and do not strip
EOF
}

prefix="" debug=0
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) [ $# -ge 2 ] || { echo "install.sh: --prefix needs a directory" >&2; usage >&2; exit 2; }
              prefix=$2; shift 2 ;;
    --prefix=*) prefix=${1#--prefix=}; shift ;;
    --debug) debug=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "install.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
if [ -z "$prefix" ]; then
  echo "install.sh: no install prefix given: pass --prefix DIR (e.g. --prefix \$HOME/.local)" >&2
  usage >&2
  exit 2
fi
[ "$(uname -s)" = Linux ] || { echo "install.sh: only Linux (ELF, sonames) is supported" >&2; exit 1; }

repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
mkdir -p "$prefix"
prefix=$(cd "$prefix" && pwd)

# Build the root package only.
if [ "$debug" = 1 ]; then profile=profiling; else profile=release; fi
cargo build -p dembond --lib --profile "$profile"
target=$(cargo metadata --no-deps --format-version 1 | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
built="$target/$profile"
version=$(cargo pkgid -p dembond); version=${version##*[#@]}

# The ABI version N: the soname build.rs gave the library; the header must say the same.
soname=$(readelf -d "$built/libdembond.so" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')
abi=${soname#libdembond.so.}
case "$abi" in ''|*[!0-9]*) echo "install.sh: $built/libdembond.so has no soname libdembond.so.N (build.rs)" >&2; exit 1 ;; esac
header_abi=$(sed -n 's/^#define DEMBOND_ABI_VERSION \([0-9]*\).*/\1/p' include/dembond.h)
if [ "$header_abi" != "$abi" ]; then
  echo "install.sh: include/dembond.h says ABI $header_abi but the library is $soname:" \
       "the header is stale (DEMBOND_BLESS=1 cargo test --test header regenerates it)" >&2
  exit 1
fi

# What a program linking the staticlib needs besides it, as rustc reports it. It depends only on
# the toolchain and on what the crate links (Cargo.toml, build.rs, #[link]), so it is kept in
# target/ under that key; otherwise one compile in a target dir of its own (the artifacts in
# target/release are left as cargo build made them).
cache_dir="$target/native-static-libs"
key=$( { rustc -vV; cat Cargo.toml build.rs; grep -rn '#\[link' src || true; } | sha256sum | cut -c1-16)
cache="$cache_dir/$key"
if [ ! -s "$cache" ]; then
  note=$(cargo rustc -p dembond --release --lib --crate-type staticlib --target-dir "$cache_dir" \
           -- --print native-static-libs 2>&1 | sed -n 's/.*note: native-static-libs: //p' | tail -1)
  [ -n "$note" ] || { echo "install.sh: rustc printed no native-static-libs" >&2; exit 1; }
  printf '%s\n' "$note" > "$cache"
fi
native=$(cat "$cache")
# For CMake: -lpthread is Threads::Threads, -lc is implicit, the rest by name.
cmake_native="Threads::Threads"
for flag in $native; do
  case "$flag" in -lpthread|-lc) ;; -l*) cmake_native="$cmake_native;${flag#-l}" ;; esac
done

# Install.
lib="$prefix/lib" real="libdembond.so.$abi.0.0"
mkdir -p "$lib/pkgconfig" "$lib/cmake/dembond" "$prefix/include"
install -m 0755 "$built/libdembond.so" "$lib/$real"
install -m 0644 "$built/libdembond.a" "$lib/libdembond.a"
if [ "$debug" = 0 ]; then
  strip --strip-unneeded "$lib/$real"
  strip --strip-debug "$lib/libdembond.a"   # the std objects inside a staticlib carry DWARF
  for f in "$lib/$real" "$lib/libdembond.a"; do
    if objdump -h "$f" | grep -q ' \.debug_'; then
      echo "install.sh: $f still has .debug_* sections after strip" >&2; exit 1
    fi
  done
fi
ln -sfn "$real" "$lib/$soname"
ln -sfn "$soname" "$lib/libdembond.so"
install -m 0644 include/dembond.h "$prefix/include/dembond.h"

cat > "$lib/pkgconfig/dembond.pc" <<EOF
prefix=$prefix
exec_prefix=\${prefix}
libdir=\${exec_prefix}/lib
includedir=\${prefix}/include

Name: dembond
Description: Bond laws for the discrete element method behind a stable C ABI (ABI $abi)
Version: $version
Cflags: -I\${includedir}
Libs: -L\${libdir} -ldembond
Libs.private: $native
EOF

cat > "$lib/cmake/dembond/dembondConfig.cmake" <<EOF
# CMake package of dembond $version (C ABI $abi), written by scripts/install.sh.
# Targets: dembond::dembond (shared, the default) and dembond::dembond_static.
# Relocatable: the prefix is found from this file's place, PREFIX/lib/cmake/dembond.
get_filename_component(_dembond_prefix "\${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
include(CMakeFindDependencyMacro)
find_dependency(Threads)
set(dembond_ABI_VERSION $abi)
if(NOT TARGET dembond::dembond)
  add_library(dembond::dembond SHARED IMPORTED)
  set_target_properties(dembond::dembond PROPERTIES
    IMPORTED_LOCATION "\${_dembond_prefix}/lib/$real"
    IMPORTED_SONAME "$soname"
    INTERFACE_INCLUDE_DIRECTORIES "\${_dembond_prefix}/include")
endif()
if(NOT TARGET dembond::dembond_static)
  add_library(dembond::dembond_static STATIC IMPORTED)
  set_target_properties(dembond::dembond_static PROPERTIES
    IMPORTED_LOCATION "\${_dembond_prefix}/lib/libdembond.a"
    IMPORTED_LINK_INTERFACE_LANGUAGES "C"
    INTERFACE_INCLUDE_DIRECTORIES "\${_dembond_prefix}/include"
    INTERFACE_LINK_LIBRARIES "$cmake_native")
endif()
unset(_dembond_prefix)
EOF

# Cargo's reading of semver: a request is met by this version or a newer one with the same
# leftmost non-zero component (1.x: the same major, CMake's SameMajorVersion; 0.y: the same minor).
cat > "$lib/cmake/dembond/dembondConfigVersion.cmake" <<EOF
# Version file of the dembond CMake package, written by scripts/install.sh.
set(PACKAGE_VERSION "$version")
set(PACKAGE_VERSION_COMPATIBLE FALSE)
set(PACKAGE_VERSION_EXACT FALSE)
if(PACKAGE_FIND_VERSION_RANGE)
  # find_package(dembond A...B): within the range.
  if((PACKAGE_FIND_VERSION_RANGE_MIN STREQUAL "INCLUDE" AND PACKAGE_VERSION VERSION_GREATER_EQUAL PACKAGE_FIND_VERSION_MIN
      OR PACKAGE_FIND_VERSION_RANGE_MIN STREQUAL "EXCLUDE" AND PACKAGE_VERSION VERSION_GREATER PACKAGE_FIND_VERSION_MIN)
     AND (PACKAGE_FIND_VERSION_RANGE_MAX STREQUAL "INCLUDE" AND PACKAGE_VERSION VERSION_LESS_EQUAL PACKAGE_FIND_VERSION_MAX
      OR PACKAGE_FIND_VERSION_RANGE_MAX STREQUAL "EXCLUDE" AND PACKAGE_VERSION VERSION_LESS PACKAGE_FIND_VERSION_MAX))
    set(PACKAGE_VERSION_COMPATIBLE TRUE)
  endif()
elseif(NOT PACKAGE_FIND_VERSION OR PACKAGE_FIND_VERSION VERSION_EQUAL PACKAGE_VERSION)
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
  if(PACKAGE_FIND_VERSION)
    set(PACKAGE_VERSION_EXACT TRUE)
  endif()
elseif(PACKAGE_FIND_VERSION VERSION_LESS PACKAGE_VERSION)
  string(REGEX MATCH "^([0-9]+)\\\\.([0-9]+)" _dembond_have "\${PACKAGE_VERSION}")
  set(_dembond_major "\${CMAKE_MATCH_1}")
  set(_dembond_minor "\${CMAKE_MATCH_2}")
  if(_dembond_major EQUAL 0)
    if(PACKAGE_FIND_VERSION_MAJOR EQUAL 0 AND PACKAGE_FIND_VERSION_MINOR EQUAL _dembond_minor)
      set(PACKAGE_VERSION_COMPATIBLE TRUE)
    endif()
  elseif(PACKAGE_FIND_VERSION_MAJOR EQUAL _dembond_major)
    set(PACKAGE_VERSION_COMPATIBLE TRUE)
  endif()
endif()
# A 64-bit library: not for a 32-bit build.
if(CMAKE_SIZEOF_VOID_P AND NOT CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(PACKAGE_VERSION "\${PACKAGE_VERSION} (64bit)")
  set(PACKAGE_VERSION_UNSUITABLE TRUE)
endif()
EOF

echo
echo "install.sh: installed dembond $version (C ABI $abi$([ "$debug" = 1 ] && echo ', with debug info')) into $prefix:"
for f in "lib/$real" "lib/$soname" lib/libdembond.so lib/libdembond.a include/dembond.h \
         lib/pkgconfig/dembond.pc lib/cmake/dembond/dembondConfig.cmake lib/cmake/dembond/dembondConfigVersion.cmake; do
  if [ -L "$prefix/$f" ]; then
    printf '  %-45s -> %s\n' "$f" "$(readlink "$prefix/$f")"
  else
    printf '  %-45s %10s bytes\n' "$f" "$(stat -c %s "$prefix/$f")"
  fi
done
cat <<EOF
Use it:
  pkg-config: PKG_CONFIG_PATH=$lib/pkgconfig c++ app.cpp \$(pkg-config --cflags --libs dembond) -Wl,-rpath,$lib
              static: c++ app.cpp \$(pkg-config --cflags dembond) $lib/libdembond.a -Wl,--as-needed \$(pkg-config --static --libs dembond)
  CMake:      find_package(dembond $(echo "$version" | cut -d. -f1,2) REQUIRED) + target_link_libraries(app PRIVATE dembond::dembond),
              configured with -DCMAKE_PREFIX_PATH=$prefix (or dembond::dembond_static)
  $lib is not on the loader's path: link with -Wl,-rpath,$lib or set LD_LIBRARY_PATH=$lib
  (CMake's build tree gets the rpath by itself).
EOF
