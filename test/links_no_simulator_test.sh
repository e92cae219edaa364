#!/usr/bin/env bash
# The product does not depend on the simulator: the servo and the replay link
# no Bullet (the simulator's engine) and define no libunveil_sim code.
# Usage: links_no_simulator_test.sh EXECUTABLE...
set -euo pipefail
pattern='unveil::(RaycastCamera|SceneWorld|SimNode|SimulatedUr5e|CameraSensor|PaperVisibilitySensor|FreeCamera|LoadSceneFile|RunClosedLoop|RunScene)'
failed=0
for exe in "$@"; do
  bullet=$(ldd "$exe" | grep -ci bullet || true)
  symbols=$(nm -C --defined-only "$exe" | wc -l)
  sim=$(nm -C --defined-only "$exe" | grep -cE "$pattern" || true)
  echo "$(basename "$exe"): $bullet Bullet libraries, $sim simulator symbols of $symbols defined"
  # A stripped executable would prove nothing.
  [ "$symbols" -gt 100 ] || { echo "FAIL: $exe has no symbol table to check"; failed=1; }
  [ "$bullet" -eq 0 ] && [ "$sim" -eq 0 ] || failed=1
done
[ "$failed" -eq 0 ] || { echo "FAIL: the product links the simulator"; exit 1; }
echo "1 passed, 0 failed"
