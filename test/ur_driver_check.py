"""Judges a run of unveil-ur against the ur_rtde stand-in (ur_driver_process_test.sh) on the
processes' own records, which hold whatever the machine's load did to the timing:
the node's log (one row per RTDE period: the state's utime and modes, its decision, the joint
speeds, when the last twist was accepted), the stand-in's log of the calls the bridge made, and
the robot status messages the twist source received.

  ur_driver_check.py run NODE_CSV CALLS_JSONL STATUS_TXT MAX_JOINT_SPEED TIMEOUT_US
  ur_driver_check.py dry-run NODE_CSV CALLS_JSONL STATUS_TXT
Prints what it measured; exits 1 with the first broken rule.
"""
import csv
import json
import math
import sys


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def read_rows(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path}: no rows")
    for r in rows:
        r["utime"] = int(r["utime"])
        r["safety_mode"] = int(r["safety_mode"])
        r["qdot"] = [float(r[f"qdot{j}"]) for j in range(1, 7)]
        r["accepted"] = int(r["accepted_utime"]) if r["accepted_utime"] else None
    return rows


def read_calls(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def read_status(path):
    statuses = []
    with open(path) as f:
        for line in f:
            utime, mode, safety, dry, reason = line.rstrip("\n").split(",", 4)
            statuses.append({"utime": int(utime), "mode": int(mode), "safety": int(safety), "dry": int(dry),
                             "reason": reason})
    return statuses


def between(calls, name, start, end):
    return [c for c in calls if c["call"] == name and start <= c["utime"] < end]


def check_run(rows, calls, statuses, max_speed, timeout_us):
    speeds = [c for c in calls if c["call"] == "speedJ"]
    for c in speeds:
        if not all(math.isfinite(v) and abs(v) <= max_speed * (1 + 1e-9) for v in c["qd"]):
            fail(f"speedJ over the limit {max_speed} rad/s or not finite at utime {c['utime']}: {c['qd']}")
    # The rule, on every row: moving exactly while the last twist was accepted within the timeout,
    # before the first state that was not normal.
    halted_from = next((i for i, r in enumerate(rows) if r["safety_mode"] not in (1, 2)), None)
    for i, r in enumerate(rows):
        fresh = r["accepted"] is not None and r["utime"] - r["accepted"] <= timeout_us
        expected = "halted" if halted_from is not None and i >= halted_from else ("moving" if fresh else "stopped")
        if r["mode"] != expected:
            fail(f"row {i + 2} (utime {r['utime']}): {r['mode']}, the rule says {expected}")
        if r["mode"] != "moving" and any(r["qdot"]):
            fail(f"row {i + 2}: {r['mode']} with joint speeds {r['qdot']}")
    # Each stale stop: the bridge stopped the arm in that very period and sent no speed until the
    # node moved it again.
    stale_stops = 0
    for i in range(1, len(rows)):
        if rows[i]["mode"] == "stopped" and rows[i - 1]["mode"] == "moving":
            stale_stops += 1
            late = rows[i]["utime"] - rows[i]["accepted"] - timeout_us
            nxt = rows[i + 1]["utime"] if i + 1 < len(rows) else math.inf
            resumed = next((r["utime"] for r in rows[i:] if r["mode"] != "stopped"), math.inf)
            # Stopped by the end of that period: a speedStop in it, or one before it with no speedJ
            # since (a late reply of the node's had already stopped the arm).
            last = [c for c in calls if c["call"] in ("speedJ", "speedStop") and c["utime"] < nxt]
            if not last or last[-1]["call"] != "speedStop":
                fail(f"the arm not stopped by the end of the period of the stop at utime {rows[i]['utime']}")
            if between(calls, "speedJ", rows[i]["utime"], resumed):
                fail(f"speedJ between the stop at utime {rows[i]['utime']} and the next move")
            print(f"stale stop at utime {rows[i]['utime']}: {late / 1000:.3f} ms past the timeout; "
                  f"the period before was {(rows[i]['utime'] - rows[i - 1]['utime']) / 1000:.3f} ms")
    if stale_stops == 0:
        fail("the twists' silence never stopped the arm")
    moving = sum(r["mode"] == "moving" for r in rows)
    print(f"{len(rows)} periods: {moving} moving, {len(speeds)} speedJ, {stale_stops} stale stop(s), "
          f"fastest joint {max((max(abs(v) for v in c['qd']) for c in speeds), default=0):.4f} rad/s "
          f"(limit {max_speed})")
    if halted_from is None:
        fail("the stand-in's protective stop never reached the node")
    first = rows[halted_from]["utime"]
    if not between(calls, "speedStop", first, math.inf):
        fail("no speedStop after the protective stop")
    if between(calls, "speedJ", first, math.inf):
        fail(f"speedJ after the protective stop at utime {first}")
    # The arm may stop between the state the bridge read and the command it sends (as a real one
    # may): that speedJ is refused by the arm, and must answer a state from before the stop.
    refused = [c for c in speeds if c["refused"]]
    if len(refused) > 1:
        fail(f"{len(refused)} speedJ refused by the protective-stopped arm; at most the one in flight may be")
    cleared = next((r for r in rows[halted_from:] if r["safety_mode"] == 1), None)
    if cleared is None:
        fail("the protective stop was never cleared on the stand-in: 'never resumed' was not tried")
    after = sum(1 for r in rows if r["utime"] >= cleared["utime"])
    print(f"protective stop at utime {first}: halted for the {len(rows) - halted_from} periods left, "
          f"{after} of them after it was cleared; {len(refused)} speedJ in flight refused by the arm")
    halted_statuses = [s for s in statuses if s["mode"] == 2 and "protective stop" in s["reason"]]
    if not halted_statuses:
        fail(f"no UNVEIL_ROBOT_STATUS saying halted by the protective stop among {len(statuses)} received")
    print(f"{len(statuses)} status messages received, {len(halted_statuses)} of them halted by the protective stop")


def check_dry_run(rows, calls, statuses):
    control = [c for c in calls if c["call"] not in ("RTDEReceiveInterface", "protective_stop",
                                                     "protective_stop_cleared")]
    if control:
        fail(f"the dry run called the control interface: {control[0]}")
    computed = sum(1 for r in rows if r["mode"] == "moving" and any(r["qdot"]))
    if computed == 0:
        fail("the dry run computed no joint speeds")
    if not statuses or not all(s["dry"] == 1 for s in statuses):
        fail(f"the status did not say dry run ({len(statuses)} messages)")
    print(f"dry run: {len(rows)} periods, {computed} joint speed commands computed, 0 calls to the control "
          f"interface; {len(statuses)} status messages, all dry run")


def main():
    kind = sys.argv[1]
    rows, calls, statuses = read_rows(sys.argv[2]), read_calls(sys.argv[3]), read_status(sys.argv[4])
    if kind == "run":
        check_run(rows, calls, statuses, float(sys.argv[5]), int(sys.argv[6]))
    else:
        check_dry_run(rows, calls, statuses)


if __name__ == "__main__":
    main()
