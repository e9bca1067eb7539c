#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a time each (make fuzz, .ci/run):
#   tests/fuzz/run_fuzz.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
# Each target starts from its seeds (tests/fuzz/seeds.txt) and its past findings
# (tests/fuzz/regressions/<target>/) in a fresh corpus under BUILD_DIR/fuzz-corpus,
# under ASan+UBSan with a 10 s per-input timeout and a 2 GiB memory limit. Prints each
# target's executions, coverage and findings; exits 1 if any target found a crash,
# leak, timeout or out-of-memory (the input is under BUILD_DIR/fuzz-findings/<target>/;
# add it to tests/fuzz/regressions/<target>/ with the fix). FUZZ_SEED (environment)
# fixes libFuzzer's random seed, so that a run (CI's) can be repeated input for input;
# unset, every run explores anew.
set -uo pipefail
build=${1:?usage: run_fuzz.sh BUILD_DIR SECONDS [TARGET...]}
seconds=${2:?usage: run_fuzz.sh BUILD_DIR SECONDS [TARGET...]}
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$build" && pwd)
targets=("$@")
if (( ${#targets[@]} == 0 )); then
  for f in "$root"/tests/fuzz/fuzz_*.cpp; do n=$(basename "$f" .cpp); targets+=("${n#fuzz_}"); done
fi
# ASan's quarantine of freed memory is capped at 64 MB: uncapped it held 2 GB of an
# EXR campaign's freed chunks and passed libFuzzer's RSS limit with 26 MB live
# (regression exr_quarantine_rss).
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1:abort_on_error=0:quarantine_size_mb=64
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
printf '%-12s %10s %8s %8s %s\n' target executions cov ft result
for t in "${targets[@]}"; do
  binary="$build/tests/fuzz/fuzz_$t"
  [[ -x $binary ]] || { echo "run_fuzz: $binary is missing (build the fuzz preset)"; exit 2; }
  corpus="$build/fuzz-corpus/$t"; findings="$build/fuzz-findings/$t"
  rm -rf "$corpus" "$findings"; mkdir -p "$corpus" "$findings"
  while read -r target glob; do
    [[ $target == "$t" ]] || continue
    for f in $root/$glob; do [[ -f $f ]] && cp "$f" "$corpus/"; done
  done < <(grep -E '^[a-z_]+ ' "$root/tests/fuzz/seeds.txt")
  [[ -d $root/tests/fuzz/regressions/$t ]] && cp "$root/tests/fuzz/regressions/$t"/* "$corpus/" 2>/dev/null
  log="$build/fuzz-findings/$t.log"
  seed_flag=()
  [[ -n ${FUZZ_SEED:-} ]] && seed_flag=(-seed="$FUZZ_SEED")
  (cd "$findings" && "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    "${seed_flag[@]}" -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1)
  status=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+')
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+')
  if (( status != 0 )) || compgen -G "$findings/*-*" >/dev/null; then
    result="FINDING (see $log)"; failed+=("$t")
  else
    result=ok
  fi
  printf '%-12s %10s %8s %8s %s\n' "$t" "${runs:-?}" "${cov:-?}" "${ft:-?}" "$result"
done
if (( ${#failed[@]} )); then
  echo "run_fuzz: findings in ${failed[*]}"
  for t in "${failed[@]}"; do grep -m3 -E 'ERROR|SUMMARY|runtime error' "$build/fuzz-findings/$t.log"; done
  exit 1
fi
echo "run_fuzz: ${#targets[@]} targets, $seconds s each, no findings"
