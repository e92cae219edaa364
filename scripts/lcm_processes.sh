# Sourced by the scripts and tests that run LCM processes (bash):
#   unveil_private_lcm_url    prints a udpm URL of this run's own
#   unveil_start VAR CMD...   starts CMD in the background, its PID in VAR
#   unveil_stop PID NAME [S]  stops it with SIGINT, or fails in S seconds
#   unveil_wait PID NAME S    waits at most S seconds for it to end by itself
#   unveil_until_line FILE PATTERN SKIP S
#                             waits for a line matching PATTERN after the
#                             first SKIP lines of FILE (false after S seconds)
#   unveil_sim_lines FILE     how many of unveil-sim's per-second lines FILE has
#
# Why: a background job of a non-interactive bash may start with SIGINT
# ignored (bash's rule for asynchronous commands without job control), and a
# program that installs no handler of its own then never stops on SIGINT: the
# caller hangs in `wait`. unveil_start resets SIGINT and SIGTERM to their
# defaults before the program starts (coreutils' env --default-signal), so the
# signal works whatever the caller inherited; unveil_stop never waits forever.

# A udpm URL on this host (ttl=0) that no other run is using: two test runs
# on one machine (two checkouts, CI beside a developer, a robot's live bus on
# the default 239.255.76.67:7667) must never see each other's messages. Linux
# delivers a multicast datagram to every socket bound to its port, whatever
# group the socket joined, so the port is what must differ: a random one in
# 10000-32767 (below the kernel's ephemeral range) that no UDP socket has bound
# (/proc/net/udp*), with a random group to match. The 4 MB receive buffer lets
# the ~0.5 MB clouds through (udpm drops larger messages silently otherwise).
unveil_private_lcm_url() {
  local port group hex tries=0
  while :; do
    port=$((10000 + (RANDOM * 32768 + RANDOM + $$) % 22768))
    hex=$(printf '%04X' "$port")
    if ! grep -qE "^ *[0-9]+: [0-9A-F]+:$hex " /proc/net/udp /proc/net/udp6 2>/dev/null; then
      break
    fi
    tries=$((tries + 1))
    if [ "$tries" -ge 100 ]; then
      echo "unveil_private_lcm_url: no free UDP port found in 100 tries" >&2
      return 1
    fi
  done
  group="239.255.$((RANDOM % 256)).$((1 + RANDOM % 254))"
  echo "udpm://$group:$port?ttl=0&recv_buf_size=4194304"
}

# unveil_start VAR CMD [ARGS...]: CMD in the background with SIGINT and
# SIGTERM at their defaults; its PID goes to the variable named VAR. Redirect
# by wrapping: unveil_start pid sh -c 'exec cmd > out'. (The caller's own
# redirections of this function apply to CMD as well.)
unveil_start() {
  local var=$1
  shift
  if ! env --default-signal=INT true 2> /dev/null; then
    echo "unveil_start: this env has no --default-signal (coreutils 8.31 or later needed)" >&2
    return 1
  fi
  env --default-signal=INT,TERM "$@" &
  printf -v "$var" '%s' "$!"
}

# unveil_stop PID NAME [SECONDS]: SIGINT (repeated each second), and up to
# SECONDS (default 10) for the process to exit; if it has not, one line
# naming it, SIGKILL, and return 1. The process's exit status is not checked
# (a program without a handler of its own dies of the signal, which is how it
# is asked to stop).
unveil_stop() {
  local -  # set +e for this function only: its kill and wait may fail, that is the point
  set +e
  kill -INT "$1" 2>/dev/null || { wait "$1" 2>/dev/null; return 0; }
  # Again each second: a signal that came before the program reset its
  # disposition (right after the fork) was ignored.
  _unveil_await "$1" "${3:-10}" INT || {
    echo "FAIL: $2 (pid $1) did not stop within ${3:-10} s of SIGINT; killed" >&2
    return 1
  }
  return 0
}

# unveil_wait PID NAME SECONDS: waits for a process that ends by itself, at
# most SECONDS; if it has not ended by then, one line, SIGKILL, return 1.
# Otherwise returns the process's exit status.
unveil_wait() {
  local -
  set +e
  _unveil_await "$1" "$3" || { echo "FAIL: $2 (pid $1) still running after $3 s; killed" >&2; return 1; }
  wait "$1"
}

# _unveil_await PID SECONDS [SIGNAL]: true once PID has ended (not reaped),
# sending SIGNAL each second meanwhile; after SECONDS, SIGKILL, reaped, false.
_unveil_await() {
  local i
  for ((i = 1; i <= $2 * 10; i++)); do
    kill -0 "$1" 2>/dev/null || return 0
    [ -n "${3:-}" ] && ((i % 10 == 0)) && kill "-$3" "$1" 2>/dev/null
    sleep 0.1
  done
  kill -9 "$1" 2>/dev/null
  wait "$1" 2>/dev/null
  return 1
}

# unveil_until_line FILE PATTERN SKIP SECONDS: waits for a line matching
# PATTERN after the first SKIP lines of FILE; one line and false after
# SECONDS (a bound against a hang, not a timing margin).
unveil_until_line() {
  local i
  for ((i = 0; i < $4 * 10; i++)); do
    tail -n +"$(($3 + 1))" "$1" 2>/dev/null | grep -q "$2" && return 0
    sleep 0.1
  done
  echo "FAIL: no line matching '$2' in $1 after $4 s" >&2
  return 1
}

# unveil_sim_lines FILE: the number of unveil-sim's per-second lines in FILE.
unveil_sim_lines() { grep -c "unveil-sim: t" "$1" 2>/dev/null || true; }
