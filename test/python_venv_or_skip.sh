# Sourced by the tests of the scripts on the vendors' SDKs (bash):
#   unveil_venv_or_skip SOURCE_DIR KIND VENV_DIR OUT
# sets `python` to the virtual environment's (scripts/python_venv.sh KIND
# VENV_DIR), or prints "SKIPPED: " and the reason and exits 77, where it
# cannot be made (no venv module, no wheel for the platform, no PyPI).
unveil_venv_or_skip() {
  mkdir -p "$(dirname "$4")"
  if ! python=$(bash "$1/scripts/python_venv.sh" "$2" "$3" 2> "$4.venv.err"); then
    echo "SKIPPED: $(cat "$4.venv.err")"
    exit 77
  fi
}
