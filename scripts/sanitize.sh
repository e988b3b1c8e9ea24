#!/usr/bin/env bash
# The C examples under AddressSanitizer + UndefinedBehaviorSanitizer, then under valgrind memcheck,
# linked against the Rust static library. `--quick` runs fewer steps (CI).
set -euo pipefail
cd "$(dirname "$0")/.."
steps=4000
[ "${1:-}" = "--quick" ] && steps=400
cargo build --release --quiet
lib=target/release/libdembond.a
libs="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"
out=target/sanitize
mkdir -p "$out"
# A small exported model for the C DEM loop.
./target/release/dembond run scenes/small_tension.toml --out "$out/run" --quiet --max-steps 1 \
  --export-packing "$out/model.txt"
programs=(single_contact minimal abi_layout tension_host)
args_for() {
  case "$1" in
    single_contact) echo "--steps 500" ;;
    tension_host) echo "$out/model.txt $steps 100" ;;
    *) echo "" ;;
  esac
}
for p in "${programs[@]}"; do
  cc -std=c99 -Wall -Wextra -Werror -pedantic -g -O1 -fno-omit-frame-pointer \
    -fsanitize=address,undefined -fno-sanitize-recover=all -Iinclude "c_examples/$p.c" "$lib" $libs \
    -o "$out/${p}_asan"
  cc -std=c99 -Wall -Wextra -Werror -pedantic -g -O1 -Iinclude "c_examples/$p.c" "$lib" $libs \
    -o "$out/${p}_plain"
done
for p in "${programs[@]}"; do
  # shellcheck disable=SC2046
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$out/${p}_asan" $(args_for "$p") > "$out/${p}_asan.txt"
  echo "asan+ubsan clean: $p"
done
if command -v valgrind >/dev/null 2>&1; then
  for p in "${programs[@]}"; do
    # shellcheck disable=SC2046
    valgrind --quiet --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite \
      "$out/${p}_plain" $(args_for "$p") > "$out/${p}_valgrind.txt"
    echo "valgrind memcheck clean: $p"
  done
else
  echo "valgrind not installed: skipped"
fi
echo "sanitize: all clean"
