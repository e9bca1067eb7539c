#!/usr/bin/env bash
# Extracts the first ```c block of README.md, checks that it is examples/c/first_program.c
# word for word, builds it as strict C99 against the built library and runs it: every
# lane of the packet must hit the triangle.
set -euo pipefail
readme="$1"; example="$2"; work="$3"; cc="$4"; include="$5"; lib="$6"
mkdir -p "$work"
awk '/^```c$/{on=1; next} /^```$/{if(on){exit}} on{print}' "$readme" > "$work/first.c"
test -s "$work/first.c"
if ! diff -u "$example" "$work/first.c"; then
  echo "README.md's first C program differs from $example: keep the two the same" >&2
  exit 1
fi
"$cc" -std=c99 -pedantic-errors -Wall -Werror -I"$include" "$work/first.c" "$lib" -Wl,-rpath,"$(dirname "$lib")" -lm -o "$work/first"
out=$("$work/first")
echo "$out"
test "$(echo "$out" | grep -c 't = 2, triangle 0')" = 4
