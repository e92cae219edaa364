#!/usr/bin/env bash
# Runs the libFuzzer targets of an asan build (cmake --preset asan) for a
# while each, from a copy of their corpus (test/fuzz/corpus/NAME), and prints
# one line per target: its time, executions and findings. A finding (a crash,
# a sanitizer report, a leak, a timeout, running out of memory) leaves its
# input in OUT/NAME/ and makes the script fail. The targets run side by side,
# one per core (--jobs).
#
# Usage: scripts/fuzz.sh [--seconds N] [--jobs J] [--build DIR] [--out DIR] [--keep] [NAME...]
#   --seconds N  fuzzing time per target (default 30)
#   --jobs J     targets run at once (default: the number of cores)
#   --build DIR  the asan build (default build-asan)
#   --out DIR    logs and findings (default out/fuzz)
#   --keep       keep in test/fuzz/corpus the fewest inputs that cover the edges
#                the corpus and this run's inputs cover (its seed_* and
#                finding_* files always stay)
#   NAME         targets to run (default: every build/fuzz/fuzz_* fuzzer)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=30 jobs="$(nproc)" build="$here/build-asan" out="$here/out/fuzz" keep=0 names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: --seconds must be a whole number of seconds, got '$seconds'" >&2; exit 2 ;; esac
case "$jobs" in ''|0|*[!0-9]*) echo "fuzz.sh: --jobs must be a whole number of at least 1, got '$jobs'" >&2; exit 2 ;; esac
if [ "${#names[@]}" -eq 0 ]; then
  for f in "$build"/fuzz/fuzz_*; do [ -x "$f" ] && names+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi
if [ "${#names[@]}" -eq 0 ]; then
  echo "fuzz.sh: no fuzzer in $build/fuzz; build them first: cmake --preset asan && cmake --build --preset asan" >&2
  exit 2
fi
corpus_root="$here/test/fuzz/corpus"

# keep_corpus FUZZER CORPUS NEW: CORPUS becomes its seeds and findings plus
# the fewest inputs of CORPUS and NEW that cover the same edges (hit counts
# not counted: the corpus stays small).
keep_corpus() {
  local merged="$work/$(basename "$2").merged" f
  rm -rf "$merged" && mkdir -p "$merged"
  (cd "$work" && TMPDIR="$work" "$1" -merge=1 -use_counters=0 "$merged" "$2" "$3") || return 1
  find "$2" -maxdepth 1 -type f ! -name 'seed_*' ! -name 'finding_*' -delete
  local kept=" "
  for f in "$2"/seed_* "$2"/finding_*; do [ -f "$f" ] && kept+="$(sha1sum < "$f" | cut -c1-40) "; done
  for f in "$merged"/*; do
    [[ "$kept" == *" $(basename "$f") "* ]] || cp "$f" "$2/"
  done
}
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for name in "${names[@]}"; do
  help="$("$build/fuzz/fuzz_$name" -help=1 2>&1 || true)"
  if [[ "$help" != *max_total_time* ]]; then
    echo "fuzz.sh: $build/fuzz/fuzz_$name is not a libFuzzer fuzzer (configure with --preset asan)" >&2
    exit 2
  fi
done
# fuzz_one NAME: fuzzes NAME and writes its line of the table to
# $work/NAME.result (and "failed" to $work/NAME.failed on a finding).
fuzz_one() {
  local name=$1 fuzzer="$build/fuzz/fuzz_$1" log="$out/$1.log" status=0 runs rate result
  rm -rf "$out/$name"
  mkdir -p "$work/$name" "$out/$name"
  # New inputs go to the work folder; the corpus is only read.
  (cd "$work" && TMPDIR="$work" "$fuzzer" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2560 \
     -print_final_stats=1 -artifact_prefix="$out/$name/" "$work/$name" "$corpus_root/$name") >"$log" 2>&1 || status=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  if [ "$status" -eq 0 ]; then
    result="no finding"
  else
    result="FINDING (exit $status): $(ls "$out/$name" | head -1); see $log"
    echo failed > "$work/$name.failed"
  fi
  printf '%-20s %8s %12s %10s %s\n' "$name" "$seconds" "${runs:-?}" "${rate:-?}" "$result" > "$work/$name.result"
  if [ "$keep" -eq 1 ] && [ "$status" -eq 0 ]; then
    keep_corpus "$fuzzer" "$corpus_root/$name" "$work/$name" >>"$log" 2>&1
  fi
}
running=0
for name in "${names[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true  # (a target's result is in its files)
    running=$((running - 1))
  fi
  fuzz_one "$name" &
  running=$((running + 1))
done
wait || true
printf '%-20s %8s %12s %10s %s\n' target seconds executions exec/s result
failed=0
for name in "${names[@]}"; do
  cat "$work/$name.result"
  [ -f "$work/$name.failed" ] && failed=1
done
exit "$failed"
