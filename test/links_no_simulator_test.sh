#!/usr/bin/env bash
# The product does not depend on the simulator: the servo and the replay link
# no Bullet (the simulator's engine) and no libunveil_sim code.
# Usage: links_no_simulator_test.sh EXECUTABLE...
set -euo pipefail
failed=0
for exe in "$@"; do
  bullet=$(ldd "$exe" | grep -ci bullet || true)
  sim=$(nm -C "$exe" | grep -cE 'unveil::(RaycastCamera|SceneWorld|SimNode|LoadSceneFile)' || true)
  echo "$(basename "$exe"): $bullet Bullet libraries, $sim simulator symbols"
  [ "$bullet" -eq 0 ] && [ "$sim" -eq 0 ] || failed=1
done
[ "$failed" -eq 0 ] || { echo "FAIL: the product links the simulator"; exit 1; }
echo "1 passed, 0 failed"
