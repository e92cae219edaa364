#!/usr/bin/env bash
# An executable links none of a layer's code: no shared library whose name
# matches LIBRARY (ldd) and no defined symbol matching SYMBOLS (nm). The
# product (the servo, the replay) links no simulator (no Bullet); the
# simulator and its studies link no LCM.
# Usage: links_none_of_test.sh WHAT LIBRARY SYMBOLS EXECUTABLE...
set -euo pipefail
what=$1 library=$2 pattern=$3
shift 3
failed=0
for exe in "$@"; do
  libraries=$(ldd "$exe" | grep -cE "$library" || true)
  symbols=$(nm -C --defined-only "$exe" | wc -l)
  found=$(nm -C --defined-only "$exe" | grep -cE "$pattern" || true)
  echo "$(basename "$exe"): $libraries $what libraries, $found $what symbols of $symbols defined"
  # A stripped executable would prove nothing.
  [ "$symbols" -gt 100 ] || { echo "FAIL: $exe has no symbol table to check"; failed=1; }
  [ "$libraries" -eq 0 ] && [ "$found" -eq 0 ] || failed=1
done
[ "$failed" -eq 0 ] || { echo "FAIL: an executable links $what code"; exit 1; }
echo "1 passed, 0 failed"
