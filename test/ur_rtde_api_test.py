"""ctest ur_rtde_api: the calls scripts/unveil_ur.py makes, as the ur_rtde stand-in (test/ur_stand_in.py)
takes them, exist on the installed ur_rtde with compatible parameters: each of the stand-in's
public methods is a method of ur_rtde's class of the same name, which takes the stand-in's
parameters in the same order (by name, where ur_rtde names them) and has defaults for the rest.
No robot is needed: the signatures are read from ur_rtde's bindings (pybind11's docstrings).

  ur_rtde_api_test.py TEST_DIR     (run with the virtual environment's python)
"""
import importlib.util
import inspect
import os
import sys

import rtde_control
import rtde_receive


def parameters(doc, name):
    """[(name, has_default)] after self, from a pybind11 signature line 'name(self: T, a: T = 1) -> R'."""
    line = next((l for l in doc.splitlines() if l.startswith(name + "(")), None)
    if line is None:
        raise SystemExit(f"FAIL: ur_rtde's {name} has no signature in its docstring: {doc[:120]!r}")
    inner = line[len(name) + 1:line.rindex(") ->")]
    parts, depth, current = [], 0, ""
    for ch in inner:
        depth += ch in "[(<{"
        depth -= ch in "])>}"
        if ch == "," and depth == 0:
            parts.append(current.strip())
            current = ""
        else:
            current += ch
    parts.append(current.strip())
    return [(p.split(":")[0].strip(), "=" in p) for p in parts[1:]]


def main():
    spec = importlib.util.spec_from_file_location("ur_stand_in", os.path.join(sys.argv[1], "ur_stand_in.py"))
    stand_in = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(stand_in)
    checked = 0
    for real in (rtde_control.RTDEControlInterface, rtde_receive.RTDEReceiveInterface):
        ours = getattr(stand_in, real.__name__)
        for name, method in inspect.getmembers(ours, inspect.isfunction):
            if name.startswith("_") and name != "__init__":
                continue
            if not hasattr(real, name):
                raise SystemExit(f"FAIL: ur_rtde's {real.__name__} has no {name}")
            theirs = parameters(getattr(real, name).__doc__ or "", name)
            mine = list(inspect.signature(method).parameters)[1:]
            if len(mine) > len(theirs):
                raise SystemExit(f"FAIL: {real.__name__}.{name} takes {len(theirs)} parameters, the stand-in {len(mine)}")
            for (their_name, _), my_name in zip(theirs, mine):
                if not their_name.startswith("arg") and their_name not in (my_name, "hostname" if my_name == "ip" else ""):
                    raise SystemExit(f"FAIL: {real.__name__}.{name}: parameter {my_name}, ur_rtde's is {their_name}")
            for their_name, has_default in theirs[len(mine):]:
                if not has_default:
                    raise SystemExit(f"FAIL: {real.__name__}.{name} needs {their_name}, which the bridge does not give")
            print(f"{real.__name__}.{name}({', '.join(mine)}): ur_rtde's takes {[n for n, _ in theirs]}")
            checked += 1
    # What scripts/record_handeye_pairs.py reads besides (no stand-in takes it: the test feeds the poses).
    for name in ("getActualTCPPose", "getActualQ"):
        if [n for n, has_default in parameters(getattr(rtde_receive.RTDEReceiveInterface, name).__doc__, name)
                if not has_default]:
            raise SystemExit(f"FAIL: RTDEReceiveInterface.{name} needs parameters record_handeye_pairs.py does not give")
        checked += 1
    print(f"{checked} calls checked against ur_rtde")


if __name__ == "__main__":
    main()
