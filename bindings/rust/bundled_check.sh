#!/usr/bin/env bash
# The `bundled` path, end to end (make rust-bundled-check). Each of the two steps
# builds libcoray from source (about 100 C++ files; README.md says how long):
#   1. `cargo package --workspace`: both crates packaged, and verified by building
#      them from the packages; `coray`'s default feature `bundled` builds libcoray.a
#      from the sources inside the packaged coray-sys (so they are complete).
#      coray-sys's own verification builds its default, `system`, and warns that no
#      libcoray is installed: expected here;
#   2. downstream_test.sh --bundled: a new project made as README.md says (`coray` by
#      path, default features) builds, and its binary runs from another folder with
#      no variables set.
# Prints each step's time and the ccache hits and misses of the C++ compilations.
# Needs what the bundled build needs (README.md: cmake, a C++20 compiler, the -dev
# packages). Exit status: 0 when both passed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$here/target}"
unset CORAY_LIB_DIR CORAY_STATIC CORAY_INCLUDE_DIR PKG_CONFIG_PATH
stats=""
if command -v ccache >/dev/null; then
  stats="$(mktemp)"
  export CCACHE_STATSLOG="$stats"   # this script's compilations only
fi
ccache_line() {
  [[ -n "$stats" ]] || return 0
  local log
  log="$(ccache --show-log-stats 2>/dev/null)"
  if grep -q -E '^ *Hits:' <<<"$log"; then
    echo "$(grep -m1 -E '^ *Hits:' <<<"$log" | tr -s ' ')$(grep -m1 -E '^ *Misses:' <<<"$log" | tr -s ' ')"
  else
    echo "no C++ compiled"
  fi
  : > "$stats"
}

cd "$here"
started=$SECONDS
# A target folder of its own, emptied first: cargo would otherwise find its earlier
# verification build fresh and build nothing. (A fixed path keeps ccache's relative
# paths, and so its hits, from run to run.)
rm -rf "$CARGO_TARGET_DIR/bundled-check"
CARGO_TARGET_DIR="$CARGO_TARGET_DIR/bundled-check" cargo package --workspace --allow-dirty --color never
echo "== bundled_check.sh: cargo package --workspace (verified, coray bundled): $((SECONDS - started)) s; ccache: $(ccache_line)"
started=$SECONDS
./downstream_test.sh --bundled
echo "== bundled_check.sh: downstream project (bundled): $((SECONDS - started)) s; ccache: $(ccache_line)"
[[ -n "$stats" ]] && rm -f "$stats"
echo "bundled_check.sh: passed"
