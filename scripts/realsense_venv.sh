#!/usr/bin/env bash
# Makes (or reuses) the virtual environment scripts/record_realsense.py runs in:
# Debian's python3 with pyrealsense2, numpy and pillow from PyPI.
# Usage: scripts/realsense_venv.sh DIR   (prints DIR/bin/python on success)
# Exit 0: ready; 77: it cannot be made here (no venv module, no wheel for
# this platform, no PyPI), with the reason on stderr.
set -uo pipefail
dir="${1:?usage: scripts/realsense_venv.sh DIR}"
python=/usr/bin/python3
[ -x "$python" ] || python=python3
check() { "$dir/bin/python" -c "import pyrealsense2, numpy, PIL; pyrealsense2.software_device" 2>/dev/null; }
if [ -x "$dir/bin/python" ] && check; then
  echo "$dir/bin/python"
  exit 0
fi
if [ -e "$dir" ]; then
  # Remade only when it is a virtual environment (this script's, say); never another folder.
  if [ ! -f "$dir/pyvenv.cfg" ]; then
    echo "realsense_venv: '$dir' exists and is not a virtual environment; give another folder" >&2
    exit 1
  fi
  rm -rf "$dir"
fi
if ! out=$("$python" -m venv "$dir" 2>&1); then
  echo "realsense_venv: '$python -m venv' failed (on Debian: apt install python3-venv): ${out##*$'\n'}" >&2
  exit 77
fi
if ! out=$("$dir/bin/pip" install --disable-pip-version-check -q pyrealsense2 numpy pillow 2>&1); then
  echo "realsense_venv: pip could not install pyrealsense2 numpy pillow: $(printf '%s' "$out" | tail -n 1)" >&2
  exit 77
fi
if ! check; then
  echo "realsense_venv: pyrealsense2 installed but does not import here" >&2
  exit 77
fi
echo "$dir/bin/python"
