# Sourced by the study tests: check_equal SINGLE MERGED fails unless
# MERGED's scenes.csv is SINGLE's byte for byte and its summary.json
# SINGLE's value for value, by $compare (golden_compare, which leaves out
# wall_time_s and threads).
check_equal() {
  local out
  cmp "$1/scenes.csv" "$2/scenes.csv" || { echo "FAIL: $2/scenes.csv differs from $1's"; exit 1; }
  out=$("$compare" "$1/summary.json" "$2/summary.json") || { echo "$out"; echo "FAIL: summary.json differs"; exit 1; }
  grep -q "largest difference 0: equal" <<< "$out" || { echo "$out"; echo "FAIL: summary.json not exactly equal"; exit 1; }
}
