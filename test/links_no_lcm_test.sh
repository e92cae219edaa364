#!/usr/bin/env bash
# The simulator and the studies do not depend on LCM: the executables built
# on them alone (the experiment in one process, the studies, the sample
# maker) link no liblcm and define no LCM node code.
# Usage: links_no_lcm_test.sh EXECUTABLE...
set -euo pipefail
pattern='unveil::(SimNode|ServoNode|LcmCloudSensor|RunSimProcess|ToCloudMessage|ToTwistMessage)|lcm::LCM'
failed=0
for exe in "$@"; do
  lcm=$(ldd "$exe" | grep -c 'liblcm\.so' || true)  # (not liblcms2, the colour library)
  symbols=$(nm -C --defined-only "$exe" | wc -l)
  nodes=$(nm -C --defined-only "$exe" | grep -cE "$pattern" || true)
  echo "$(basename "$exe"): $lcm LCM libraries, $nodes LCM node symbols of $symbols defined"
  # A stripped executable would prove nothing.
  [ "$symbols" -gt 100 ] || { echo "FAIL: $exe has no symbol table to check"; failed=1; }
  [ "$lcm" -eq 0 ] && [ "$nodes" -eq 0 ] || failed=1
done
[ "$failed" -eq 0 ] || { echo "FAIL: the simulator or the studies link LCM"; exit 1; }
echo "1 passed, 0 failed"
