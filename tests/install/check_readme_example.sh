#!/usr/bin/env bash
# Extracts the first ```c block of README.md, builds it as strict C99 against the
# built library and runs it: every lane of the packet must hit the triangle.
set -euo pipefail
readme="$1"; work="$2"; cc="$3"; include="$4"; lib="$5"
mkdir -p "$work"
awk '/^```c$/{on=1; next} /^```$/{if(on){exit}} on{print}' "$readme" > "$work/first.c"
test -s "$work/first.c"
"$cc" -std=c99 -pedantic-errors -Wall -Werror -I"$include" "$work/first.c" "$lib" -Wl,-rpath,"$(dirname "$lib")" -lm -o "$work/first"
out=$("$work/first")
echo "$out"
test "$(echo "$out" | grep -c 't = 2, triangle 0')" = 4
