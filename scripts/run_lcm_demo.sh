#!/usr/bin/env bash
# The vine experiment as two LCM processes on this host: starts unveil-servo,
# runs unveil-sim until the servo reports the motion settled (or --t-max),
# stops the servo, and writes the experiment's files and figures to OUT.
#   scripts/run_lcm_demo.sh [OUT] [SCENE]
# The bus is LCM's default group and port on this host (where lcm-spy and
# lcm-logger listen by default), or UNVEIL_LCM_URL when set (the tests give
# each run a URL of its own: scripts/lcm_processes.sh). UNVEIL_BIN_DIR: where
# the executables are (default build/bin).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$here/scripts/lcm_processes.sh"
bin="${UNVEIL_BIN_DIR:-$here/build/bin}"  # the tests give their build's
out="${1:-out/vine_lcm}"
scene="${2:-$here/data/scenes/vine.yaml}"
url="${UNVEIL_LCM_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304}"
err="$(mktemp -d)"
servo=
trap '[ -z "$servo" ] || unveil_stop "$servo" unveil-servo || true; rm -rf "$err"' EXIT

# One line, not a hang, when multicast has no route.
if ! "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" --t-max 0.1 > /dev/null 2> "$err/check.err"; then
  cat "$err/check.err" >&2
  exit 1
fi
unveil_start servo "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" 2> "$err/servo.err"
sleep 0.5
"$bin/unveil-sim" --scene "$scene" --lcm-url "$url" --t-max 30 --stop-when-settled --out "$out"
unveil_stop "$servo" unveil-servo || { cat "$err/servo.err" >&2; exit 1; }
servo=
/usr/bin/python3 "$bin/plot_run.py" "$out"
