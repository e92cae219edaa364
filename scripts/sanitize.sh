#!/usr/bin/env bash
# The sanitizer builds and the fuzzers (docs/robustness.md): every test but
# the ctest labels cluster and heavy (CMakePresets.json)
# under AddressSanitizer + UndefinedBehaviorSanitizer (preset asan, clang 14,
# in build-asan/), each libFuzzer target for a while (scripts/fuzz.sh), and
# the threaded tests (ctest label "threads": the study's workers, the
# camera's threads, the LCM nodes, the parallel v_c2) under ThreadSanitizer
# (preset tsan, in build-tsan/, only the targets those tests need).
# Needs scripts/setup.sh --sanitizers (clang-14, libclang-rt-14-dev, libomp-14-dev).
#
# Usage: scripts/sanitize.sh [--fuzz-seconds N] [--skip asan|fuzz|tsan]...
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
fuzz_seconds=30 skip=" "
while [ $# -gt 0 ]; do
  case "$1" in
    --fuzz-seconds) fuzz_seconds="$2"; shift 2 ;;
    --skip) skip+="$2 "; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "sanitize.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
command -v clang++-14 >/dev/null || {
  echo "sanitize.sh: clang++-14 not found; run: bash scripts/setup.sh --sanitizers --no-build" >&2; exit 2; }
jobs="$(nproc)"
step() { echo "== sanitize.sh: $* ($(date -u +%H:%M:%S))"; }

if [[ "$skip" != *" asan "* ]] || [[ "$skip" != *" fuzz "* ]]; then
  step "asan: configure and build"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
fi
if [[ "$skip" != *" asan "* ]]; then
  step "asan: every test but the labels cluster and heavy"
  ctest --preset asan
fi
if [[ "$skip" != *" fuzz "* ]]; then
  step "fuzz: ${fuzz_seconds} s per target"
  bash scripts/fuzz.sh --seconds "$fuzz_seconds" --build "$here/build-asan" --out "$here/out/fuzz"
fi
if [[ "$skip" != *" tsan "* ]]; then
  step "tsan: configure and build the threaded tests"
  cmake --preset tsan >/dev/null
  # The targets of the tests labelled "threads" (test/CMakeLists.txt).
  cmake --build --preset tsan -j "$jobs" --target unveil_threaded_tests
  step "tsan: the threaded tests"
  ctest --preset tsan
fi
step "done"
