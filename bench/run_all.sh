#!/usr/bin/env bash
# run_all.sh BUILD_DIR OUT_DIR — run every benchmark program and plot script.
#
#   BUILD_DIR   the CMake build folder (the programs are in BUILD_DIR/bench/)
#   OUT_DIR     where the CSV and PNG files go (created)
#
# Environment: BENCH_ARGS is appended to every program's arguments (e.g.
# BENCH_ARGS=--quick for a smoke run); BENCH_TIMEOUT caps each program (seconds,
# default 900); PEER_TIMEOUT caps bench/peers/peer_bench.py (default 2400: about 17-20
# minutes on 2 cores, 2 with --quick).
#
# To add a benchmark: append its program name to BENCHES (its arguments, if any,
# after a colon: "name:--flag value"), and its plot script, if any, to PLOTS. Every
# program gets --out OUT_DIR and should write its own uniquely named files there.
# A missing program or a failing one (or plot script) makes this script exit 1 after
# the others ran.
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR OUT_DIR" >&2
  exit 2
fi
BUILD_DIR=$1
OUT_DIR=$2
HERE=$(cd "$(dirname "$0")" && pwd)

BENCHES=(
  "ray_bench"
  "build_bench"
  "tonemap_bench"
  "texture_bench"
  "render_bench"
  "ies_bench"
  "brdf_bench"
  "area_light_bench"
  "light_bench"
  "seed_scenes_bench"
  "aa_bench"
  "kernel_bench"
  "visibility_bench"
)
PLOTS=(
  "plot_rays.py"
  "plot_area_light.py"
  "plot_aa.py"
  "plot_build.py"
)
# Python scripts, run as: python3 SCRIPT --out OUT_DIR (paths from the repository root).
SCRIPTS=(
  "bindings/python/bench_overhead.py"
  "bench/distributed_bench.py"
)

mkdir -p "$OUT_DIR" || exit 1
failed=()
timeout_s=${BENCH_TIMEOUT:-900}
start_all=$(date +%s)

for entry in "${BENCHES[@]}"; do
  name=${entry%%:*}
  args=""
  [ "$entry" != "$name" ] && args=${entry#*:}
  exe="$BUILD_DIR/bench/$name"
  if [ ! -x "$exe" ]; then
    echo "run_all: $exe not found (build it: cmake --build --preset release --target $name)" >&2
    failed+=("$name (missing)")
    continue
  fi
  echo "=== $name $args ${BENCH_ARGS:-}"
  start=$(date +%s)
  # shellcheck disable=SC2086  # args are words on purpose
  timeout "$timeout_s" "$exe" --out "$OUT_DIR" $args ${BENCH_ARGS:-} 2>&1 | tee "$OUT_DIR/$name.log"
  rc=${PIPESTATUS[0]}
  echo "=== $name: exit $rc after $(( $(date +%s) - start )) s"
  [ "$rc" -ne 0 ] && failed+=("$name (exit $rc)")
done

for script in "${SCRIPTS[@]}"; do
  echo "=== $script"
  if ! python3 "$HERE/../$script" --out "$OUT_DIR" 2>&1 | tee "$OUT_DIR/$(basename "$script" .py).log"; then
    failed+=("$script")
  fi
done

# The peers (POV-Ray, Cycles) against coray: it skips, with a message, a peer that is not
# installed, and fails only when coray itself cannot run. BENCH_ARGS=--quick passes on.
peer_args=()
[[ " ${BENCH_ARGS:-} " == *" --quick "* ]] && peer_args=(--quick)
echo "=== bench/peers/peer_bench.py ${peer_args[*]}"
start=$(date +%s)
timeout "${PEER_TIMEOUT:-2400}" python3 "$HERE/peers/peer_bench.py" --out "$OUT_DIR" --build "$BUILD_DIR" "${peer_args[@]}" \
  2>&1 | tee "$OUT_DIR/peer_bench.log"
rc=${PIPESTATUS[0]}
echo "=== bench/peers/peer_bench.py: exit $rc after $(( $(date +%s) - start )) s"
[ "$rc" -ne 0 ] && failed+=("peer_bench.py (exit $rc)")

for plot in "${PLOTS[@]}"; do
  echo "=== $plot"
  if ! python3 "$HERE/$plot" "$OUT_DIR"; then
    failed+=("$plot")
  fi
done

echo "=== run_all: $(( $(date +%s) - start_all )) s; results in $OUT_DIR"
if [ ${#failed[@]} -ne 0 ]; then
  echo "run_all: FAILED: ${failed[*]}" >&2
  exit 1
fi
