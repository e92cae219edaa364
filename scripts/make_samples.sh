#!/usr/bin/env bash
# Regenerates data/samples/ with build/bin/unveil-make-samples (build first).
# The test sample_files_test checks that the shipped files are exactly these.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rm -rf "$here/data/samples"
"$here/build/bin/unveil-make-samples" "$here/data/samples"
