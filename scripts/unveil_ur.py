#!/usr/bin/env python3
"""unveil-ur: drives a UR5e with the servo's twists, through ur_rtde.

  unveil_ur.py --robot-ip 192.168.1.10 --cell CELL.yaml [--dry-run] [--t-max S]
               [--lcm-url URL] [--log FILE] [--command-timeout S] [--max-joint-speed RAD_S]
               [--acceleration RAD_S2] [--frequency HZ]

Two processes. This bridge holds ur_rtde's receive and control interfaces and starts the C++
node, unveil-ur-node, which does the rest: every RTDE period the bridge writes the node the arm's
state (joints, joint speeds, safety and robot modes, stamped with the host's clock) and executes
the command the node answers, speedJ(qdot) or speedStop. The node turns the servo's twists
(UNVEIL_TWIST) into joint speeds with the simulator's code, stops the arm when no valid twist has
come within the command timeout, halts it for good on a protective or emergency stop, and
publishes UNVEIL_ROBOT_STATE and UNVEIL_ROBOT_STATUS (lib/ur/ur_node.h). The flags after
--frequency are the node's; their defaults are its own (unveil-ur-node --help).

Safety, besides the node's rules: ur_rtde's watchdog is set (--watchdog, 10 Hz), so the robot's
control script stops the arm if this bridge stops kicking it for 0.1 s (a hang, a crash); a reply that has
not come by the end of its period stops the arm (speedStop) until the next one does; the node
gone ends the bridge, with the arm stopped. --dry-run opens the receive interface alone and sends
nothing to the arm: the commands are computed and counted.

Setup, once (ur_rtde is a PyPI wheel; Debian 12 packages neither it nor Python LCM bindings):

  bash scripts/python_venv.sh ur ~/.venvs/unveil-ur     # prints the venv's python
  ~/.venvs/unveil-ur/bin/python scripts/unveil_ur.py --robot-ip ... --cell ...

This bridge has not been run on an arm: it is tested against a stand-in for ur_rtde's two
interfaces (test/ur_stand_in.py, --stand-in; ctest ur_driver_process), and its calls against the
installed ur_rtde's signatures (ctest ur_rtde_api).
"""
import argparse
import importlib.util
import os
import select
import signal
import struct
import subprocess
import sys
import tempfile
import time

from unveil_nodes import find_node

# lib/ur/bridge_records.h
STATE = struct.Struct("<4sIq6d6diiII")
COMMAND = struct.Struct("<4sIqiI6d")
assert STATE.size == 128 and COMMAND.size == 72
VERSION = 1
STOP, SPEED, HALTED = 0, 1, 2


def fail(message):
    print(f"unveil-ur: {message}", file=sys.stderr)
    sys.exit(1)


def load_interfaces(stand_in):
    """ur_rtde's RTDEControlInterface and RTDEReceiveInterface, or a stand-in module's."""
    if stand_in:
        spec = importlib.util.spec_from_file_location("ur_stand_in", stand_in)
        if spec is None:
            fail(f"--stand-in {stand_in}: not a Python file")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module.RTDEControlInterface, module.RTDEReceiveInterface
    try:
        import rtde_control
        import rtde_receive
    except ImportError as e:
        fail(f"{e.name} is not installed here: make the virtual environment with scripts/python_venv.sh ur DIR")
    return rtde_control.RTDEControlInterface, rtde_receive.RTDEReceiveInterface


class Replies:
    """The node's command records, matched to the state each answers."""

    def __init__(self, stream):
        self.fd = stream.fileno()
        self.buffer = b""
        self.gone = False

    def wait_for(self, utime, deadline):
        """The (kind, qdot) answering the state at `utime`, or None if it has not come by
        `deadline` (time.monotonic()); replies to older states are dropped."""
        while True:
            while len(self.buffer) >= COMMAND.size:
                record = COMMAND.unpack_from(self.buffer)
                self.buffer = self.buffer[COMMAND.size:]
                magic, version, answered, kind, _, *qdot = record
                if magic != b"UVUC" or version != VERSION or kind not in (STOP, SPEED, HALTED):
                    fail(f"the node's reply is not a command record (magic {magic!r}, version {version}, kind {kind})")
                if answered == utime:
                    return kind, qdot
            left = deadline - time.monotonic()
            if self.gone or left <= 0:
                return None
            ready, _, _ = select.select([self.fd], [], [], left)
            if ready:
                chunk = os.read(self.fd, 4096)
                if not chunk:
                    self.gone = True
                self.buffer += chunk


def main():
    parser = argparse.ArgumentParser(description="unveil-ur: the UR5e driver on ur_rtde (see the docstring)")
    parser.add_argument("--robot-ip", required=True)
    parser.add_argument("--cell", required=True, help="scene or experiment file: the arm's base, the camera's mount")
    parser.add_argument("--dry-run", action="store_true", help="read the state, compute the commands, send none")
    parser.add_argument("--t-max", type=float, help="stop after this many seconds (default: on SIGINT or SIGTERM)")
    parser.add_argument("--acceleration", type=float, default=2.0,
                        help="speedJ's joint acceleration (rad/s^2, default 2.0)")
    parser.add_argument("--deceleration", type=float, default=10.0,
                        help="speedStop's joint deceleration (rad/s^2, default 10.0, ur_rtde's)")
    parser.add_argument("--frequency", type=float, default=500.0, help="RTDE's rate (Hz, default 500, the e-Series')")
    parser.add_argument("--watchdog", type=float, default=10.0,
                        help="ur_rtde's watchdog: the controller stops the arm when the bridge kicks it less often "
                             "(Hz, default 10, ur_rtde's)")
    parser.add_argument("--lcm-url")
    parser.add_argument("--log", help="the node's log of each period (CSV)")
    parser.add_argument("--command-timeout", type=float)
    parser.add_argument("--max-joint-speed", type=float)
    parser.add_argument("--node", help="the unveil-ur-node executable (default: build/bin's, or on PATH)")
    parser.add_argument("--stand-in", help="a Python file standing in for ur_rtde (tests)")
    args = parser.parse_args()
    if not (0.0 < args.acceleration <= 40.0 and 0.0 < args.deceleration <= 40.0):
        fail(f"--acceleration and --deceleration must be in (0, 40] rad/s^2, got {args.acceleration}, {args.deceleration}")
    if not (1.0 <= args.frequency <= 500.0):
        fail(f"--frequency must be in [1, 500] Hz, got {args.frequency}")
    if not (1.0 <= args.watchdog <= args.frequency):
        fail(f"--watchdog must be in [1, --frequency] Hz, got {args.watchdog}")

    try:
        command = [find_node("unveil-ur-node", args.node), "--cell", args.cell]
    except LookupError as e:
        fail(str(e))
    for flag, value in (("--lcm-url", args.lcm_url), ("--log", args.log), ("--command-timeout", args.command_timeout),
                        ("--max-joint-speed", args.max_joint_speed)):
        if value is not None:
            command += [flag, str(value)]
    if args.dry_run:
        command.append("--dry-run")
    period = 1.0 / args.frequency

    control_class, receive_class = load_interfaces(args.stand_in)
    control = None
    # ur_rtde prints its own line on a failed connection: it goes into ours.
    said = tempfile.TemporaryFile()
    saved_stderr = os.dup(2)
    os.dup2(said.fileno(), 2)
    try:
        receive = receive_class(args.robot_ip, args.frequency)
        if not args.dry_run:
            control = control_class(args.robot_ip, args.frequency)
        connect_error = None
    except RuntimeError as e:
        connect_error = str(e)
    finally:
        os.dup2(saved_stderr, 2)
        os.close(saved_stderr)
        said.seek(0)
        printed = said.read().decode(errors="replace").strip()
    if connect_error is not None:
        fail(f"--robot-ip {args.robot_ip}: cannot connect to the arm: {connect_error}"
             + (f" ({'; '.join(printed.splitlines())})" if printed else ""))
    if printed:
        print(printed, file=sys.stderr)
    try:
        node = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=0)
    except OSError as e:
        if control is not None:
            control.stopScript()
        fail(f"cannot start {command[0]}: {e}")
    if control is not None:
        # The robot stops its control script when this bridge does not kick it at this rate.
        control.setWatchdog(args.watchdog)

    stopping = []
    signal.signal(signal.SIGINT, lambda *_: stopping.append(1))
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(1))
    replies = Replies(node.stdout)
    counts = {"periods": 0, "speedJ": 0, "speedStop": 0, "late": 0, "computed": 0}
    arm_stopped = True
    halted = False
    start = time.monotonic()
    error = None

    def stop_arm():
        nonlocal arm_stopped
        if control is not None and not arm_stopped:
            try:
                control.speedStop(args.deceleration)
            except RuntimeError as e:  # the control script already stopped (a protective stop)
                print(f"unveil-ur: speedStop: {e}", file=sys.stderr)
            counts["speedStop"] += 1
        arm_stopped = True

    try:
        while not stopping and (args.t_max is None or time.monotonic() - start < args.t_max):
            t_start = control.initPeriod() if control is not None else time.monotonic()
            period_start = time.monotonic()
            utime = time.time_ns() // 1000
            q = list(receive.getActualQ())
            qdot = list(receive.getActualQd())
            record = STATE.pack(b"UVUS", VERSION, utime, *q, *qdot, int(receive.getSafetyMode()),
                                int(receive.getRobotMode()), 0, 0)
            try:
                node.stdin.write(record)
            except BrokenPipeError:
                error = "the node has ended"
                break
            counts["periods"] += 1
            # The first reply waits for the node to start (the arm is still); then one period.
            reply = replies.wait_for(utime, period_start + (period if counts["periods"] > 1 else 10.0))
            if reply is None:
                stop_arm()
                if replies.gone:
                    error = "the node has ended"
                    break
                counts["late"] += 1
            else:
                kind, speeds = reply
                if kind == SPEED:
                    counts["computed"] += 1
                    if control is not None:
                        control.speedJ(speeds, args.acceleration, period)
                        counts["speedJ"] += 1
                        arm_stopped = False
                else:
                    stop_arm()
                    if kind == HALTED and not halted:
                        halted = True
                        print("unveil-ur: the node has halted the arm (its reason is on UNVEIL_ROBOT_STATUS and "
                              "in its summary): clear the cause on the pendant, then restart unveil-ur",
                              file=sys.stderr)
            if control is not None:
                control.kickWatchdog()
                control.waitPeriod(t_start)
            else:
                left = period_start + period - time.monotonic()
                if left > 0:
                    time.sleep(left)
    finally:
        stop_arm()
        if control is not None:
            control.stopScript()
        try:
            node.stdin.close()
        except BrokenPipeError:
            pass
        try:
            node.wait(timeout=10)
        except subprocess.TimeoutExpired:
            node.kill()
            node.wait()
    print(f"unveil-ur: {counts['periods']} periods{' (dry run)' if args.dry_run else ''}: "
          f"{counts['computed']} speed commands computed, {counts['speedJ']} sent (speedJ), "
          f"{counts['speedStop']} speedStop, {counts['late']} replies late (arm stopped for them); "
          f"the node exited with {node.returncode}", file=sys.stderr)
    if error:
        fail(error)
    return 0 if node.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
