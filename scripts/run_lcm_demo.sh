#!/usr/bin/env bash
# The vine experiment as two LCM processes on this host: starts unveil-servo,
# runs unveil-sim until the servo reports the motion settled (or --t-max),
# stops the servo, and writes the experiment's files and figures to OUT.
#   scripts/run_lcm_demo.sh [OUT] [SCENE]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$here/build/bin"
out="${1:-out/vine_lcm}"
scene="${2:-$here/data/scenes/vine.yaml}"
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'

# One line, not a hang, when multicast has no route.
if ! "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" --t-max 0.1 > /dev/null 2> "${TMPDIR:-/tmp}/unveil-lcm-check.err"; then
  cat "${TMPDIR:-/tmp}/unveil-lcm-check.err" >&2
  exit 1
fi
"$bin/unveil-servo" --scene "$scene" --lcm-url "$url" 2> "${TMPDIR:-/tmp}/unveil-servo.err" &
servo=$!
trap 'kill -INT "$servo" 2>/dev/null || true' EXIT
sleep 0.5
"$bin/unveil-sim" --scene "$scene" --lcm-url "$url" --t-max 30 --stop-when-settled --out "$out"
kill -INT "$servo"
wait "$servo" || true
trap - EXIT
/usr/bin/python3 "$bin/plot_run.py" "$out"
