#!/usr/bin/env bash
# The shared library's ABI against the baseline of this release (abi/libcoray.so.0.abi,
# made by `make abi-baseline`), with libabigail: every exported function and every type
# of coray.h that they reach must be unchanged. Added functions pass (--no-added-syms);
# anything else abidiff reports fails, with its report: a removed or changed function,
# a struct field moved or retyped, an enum value renumbered. Appending a field to a
# struct_size struct is compatible by coray's rules (coray.h, "Descriptors"), but is
# reported too: check the report says only that, then refresh the baseline.
# First the check checks itself: mutated copies of the current ABI (a function gone,
# a field moved) must fail.
#   check_abi.sh LIBCORAY_SO REPO WORK_DIR
set -euo pipefail
lib="$1"; repo="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
baseline="$repo/abi/libcoray.so.0.abi"
abidw --headers-dir "$repo/include/coray" --suppressions "$repo/abi/coray.suppr" --no-corpus-path --no-comp-dir-path \
  --no-show-locs --out-file "$work/current.abi" "$lib"
functions=$(grep -c "<function-decl name='coray_" "$work/current.abi" || true)
exported=$(nm -D --defined-only "$lib" | grep -c " T coray_")
if [[ "$functions" != "$exported" ]]; then
  echo "the ABI dump describes $functions of the $exported exported functions (debug info of src/capi missing?)"
  exit 1
fi

compare() { abidiff --no-added-syms "$1" "$2" > "$3"; }

python3 - "$work/current.abi" "$work" <<'PY'
import re, sys
abi, work = open(sys.argv[1]).read(), sys.argv[2]
gone = re.sub(r"\s*<elf-symbol name='coray_scene_commit' [^>]*/>", "", abi, count=1)
gone = re.sub(r"\s*<function-decl name='coray_scene_commit' .*?</function-decl>", "", gone, count=1, flags=re.S)
open(f"{work}/function_removed.abi", "w").write(gone)
desc = re.search(r"<class-decl name='CorayCameraDesc'.*?</class-decl>", abi, re.S).group(0)
moved = desc.replace("layout-offset-in-bits='32'", "layout-offset-in-bits='64'", 1)
open(f"{work}/field_moved.abi", "w").write(abi.replace(desc, moved))
PY
for mutant in function_removed field_moved; do
  if compare "$work/current.abi" "$work/$mutant.abi" "$work/$mutant.report"; then
    echo "self-check: abidiff did not report the mutation '$mutant'"; exit 1
  fi
done

if ! compare "$baseline" "$work/current.abi" "$work/report.txt"; then
  echo "libcoray's ABI differs from the baseline abi/libcoray.so.0.abi:"
  cat "$work/report.txt"
  echo "A removed or changed function, or a moved, resized or retyped field, breaks programs"
  echo "built against this release: undo it. If the report shows only fields appended to"
  echo "struct_size structs, the change is compatible: run 'make abi-baseline' and commit it."
  exit 1
fi
echo "ABI: $exported functions and the types they use match the baseline"
