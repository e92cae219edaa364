"""A stand-in for ur_rtde's two interfaces, as scripts/unveil_ur.py uses them (--stand-in), the way
ros2_control's mock hardware stands in for an arm: RTDEReceiveInterface reports the joints of an arm
that integrates the commanded joint speeds in real time, on unveil's UR5e model (its joint position
limits, lib/robot/ur5e.h: +-2 pi, the elbow +-pi; the speed ramps at speedJ's acceleration and
speedStop's deceleration, as the controller's do); RTDEControlInterface takes the calls and writes
each to a log. Like the robot, it stops the arm when the watchdog is not kicked in time, and after a
protective stop it refuses speedJ.

Configured by the environment variable UNVEIL_UR_STAND_IN, a JSON object:
  log                 path of the call log: one JSON object per line
                      {"utime": host µs, "call": "speedJ", "qd": [...], "acceleration": a, "time": t}
  q0                  the start joints (rad; default vine.yaml's start)
  protective_stop_at  seconds after the receive interface is made: the safety mode becomes 3
  protective_stop_for seconds later it is 1 again (the operator cleared the stop on the pendant)
"""
import json
import math
import os
import threading
import time

Q_MIN = [-2 * math.pi, -2 * math.pi, -math.pi, -2 * math.pi, -2 * math.pi, -2 * math.pi]
Q_MAX = [2 * math.pi, 2 * math.pi, math.pi, 2 * math.pi, 2 * math.pi, 2 * math.pi]
VINE_START = [math.radians(d) for d in (-103.419, -95.370, 96.100, -25.386, -155.383, 157.350)]


class _Arm:
    """The arm both interfaces share."""

    def __init__(self):
        self.config = json.loads(os.environ.get("UNVEIL_UR_STAND_IN", "{}"))
        self.q = list(self.config.get("q0", VINE_START))
        self.qd = [0.0] * 6
        self.target = [0.0] * 6
        self.acceleration = 10.0
        self.safety_mode = 1
        self.stopped_once = False
        self.lock = threading.Lock()
        self.start = time.monotonic()
        self.last = self.start
        self.watchdog_period = None
        self.kicked = self.start
        self.log = open(self.config["log"], "a") if "log" in self.config else None

    def write(self, **entry):
        if self.log:
            entry = {"utime": time.time_ns() // 1000, **entry}
            self.log.write(json.dumps(entry) + "\n")
            self.log.flush()

    def advance(self):
        """Integrates from the last update to now."""
        now = time.monotonic()
        stop_at = self.config.get("protective_stop_at")
        if stop_at is not None and not self.stopped_once and now - self.start >= stop_at:
            self.safety_mode, self.stopped_once = 3, True
            self.target, self.acceleration = [0.0] * 6, 40.0
            self.write(call="protective_stop")
        clear_at = None if stop_at is None else stop_at + self.config.get("protective_stop_for", math.inf)
        if self.safety_mode == 3 and now - self.start >= clear_at:
            self.safety_mode = 1
            self.write(call="protective_stop_cleared")
        if self.watchdog_period and now - self.kicked > self.watchdog_period and any(self.target):
            self.target, self.acceleration = [0.0] * 6, 10.0
            self.write(call="watchdog_stop")
        dt = now - self.last
        self.last = now
        for j in range(6):
            step = self.acceleration * dt
            self.qd[j] += max(-step, min(step, self.target[j] - self.qd[j]))
            self.q[j] = max(Q_MIN[j], min(Q_MAX[j], self.q[j] + self.qd[j] * dt))
            if self.q[j] in (Q_MIN[j], Q_MAX[j]):
                self.qd[j] = 0.0


_ARM = None


def _arm():
    global _ARM
    if _ARM is None:
        _ARM = _Arm()
    return _ARM


class RTDEReceiveInterface:
    def __init__(self, ip, frequency=500.0):
        self.arm = _arm()
        self.arm.write(call="RTDEReceiveInterface", ip=ip, frequency=frequency)

    def getActualQ(self):
        with self.arm.lock:
            self.arm.advance()
            return list(self.arm.q)

    def getActualQd(self):
        with self.arm.lock:
            return list(self.arm.qd)

    def getSafetyMode(self):
        with self.arm.lock:
            return self.arm.safety_mode

    def getRobotMode(self):
        return 7


class RTDEControlInterface:
    def __init__(self, ip, frequency=500.0):
        self.arm = _arm()
        self.period = 1.0 / frequency
        self.arm.write(call="RTDEControlInterface", ip=ip, frequency=frequency)

    def setWatchdog(self, min_frequency=10.0):
        with self.arm.lock:
            self.arm.watchdog_period = 1.0 / min_frequency
            self.arm.kicked = time.monotonic()
        self.arm.write(call="setWatchdog", min_frequency=min_frequency)
        return True

    def kickWatchdog(self):
        with self.arm.lock:
            self.arm.kicked = time.monotonic()
        return True

    def speedJ(self, qd, acceleration=0.5, time=0.0):
        with self.arm.lock:
            self.arm.advance()
            refused = self.arm.safety_mode != 1
            if not refused:
                self.arm.target = [float(v) for v in qd]
                self.arm.acceleration = float(acceleration)
            self.arm.write(call="speedJ", qd=[float(v) for v in qd], acceleration=acceleration, time=time,
                           refused=refused)
        return not refused

    def speedStop(self, a=10.0):
        with self.arm.lock:
            self.arm.advance()
            self.arm.target, self.arm.acceleration = [0.0] * 6, float(a)
            self.arm.write(call="speedStop", a=a)

    def stopScript(self):
        self.arm.write(call="stopScript")

    def initPeriod(self):
        return time.monotonic()

    def waitPeriod(self, t_start):
        left = t_start + self.period - time.monotonic()
        if left > 0:
            time.sleep(left)
