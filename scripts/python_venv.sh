#!/usr/bin/env bash
# Makes (or reuses) a virtual environment of Debian's python3 with packages
# from PyPI, for the scripts on the vendors' SDKs:
#   scripts/python_venv.sh realsense DIR   pyrealsense2, numpy, pillow (record_realsense.py)
#   scripts/python_venv.sh ur DIR          ur_rtde (unveil_ur.py)
#   scripts/python_venv.sh cell DIR        both (record_handeye_pairs.py)
# Prints DIR/bin/python on success. Exit 0: ready; 77: it cannot be made
# here (no venv module, no wheel for this platform, no PyPI), with the
# reason on stderr; 1: DIR is a folder that is not a virtual environment.
set -uo pipefail
usage="usage: scripts/python_venv.sh realsense|ur|cell DIR"
kind="${1:?$usage}" dir="${2:?$usage}"
case "$kind" in
  realsense) packages=(pyrealsense2 numpy pillow) check="import pyrealsense2, numpy, PIL; pyrealsense2.software_device" ;;
  ur) packages=(ur_rtde) check="import rtde_control, rtde_receive" ;;
  cell) packages=(pyrealsense2 numpy pillow ur_rtde) check="import pyrealsense2, numpy, PIL, rtde_receive" ;;
  *) echo "python_venv: '$kind' is not realsense, ur or cell; $usage" >&2; exit 1 ;;
esac
python=/usr/bin/python3
[ -x "$python" ] || python=python3
ready() { "$dir/bin/python" -c "$check" 2>/dev/null; }
if [ -x "$dir/bin/python" ] && ready; then
  echo "$dir/bin/python"
  exit 0
fi
if [ -e "$dir" ]; then
  # Remade only when it is a virtual environment (this script's, say); never another folder.
  if [ ! -f "$dir/pyvenv.cfg" ]; then
    echo "python_venv: '$dir' exists and is not a virtual environment; give another folder" >&2
    exit 1
  fi
  rm -rf "$dir"
fi
if ! out=$("$python" -m venv "$dir" 2>&1); then
  echo "python_venv: '$python -m venv' failed (on Debian: apt install python3-venv): ${out##*$'\n'}" >&2
  exit 77
fi
if ! out=$("$dir/bin/pip" install --disable-pip-version-check -q "${packages[@]}" 2>&1); then
  echo "python_venv: pip could not install ${packages[*]}: $(printf '%s' "$out" | tail -n 1)" >&2
  exit 77
fi
if ! ready; then
  echo "python_venv: ${packages[*]} installed but do not import here" >&2
  exit 77
fi
echo "$dir/bin/python"
