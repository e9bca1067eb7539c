#!/usr/bin/env bash
# Two copies of libcoray, loaded side by side with RTLD_LOCAL, each tracing its
# own scene in one process.
set -euo pipefail
loader="$1"; lib="$2"; dir="$3"
mkdir -p "$dir"
cp "$lib" "$dir/libcoray_copy_a.so"
cp "$lib" "$dir/libcoray_copy_b.so"
"$loader" "$dir/libcoray_copy_a.so" "$dir/libcoray_copy_b.so"
