"""The plot scripts, from the build's folder (where the apps run them), on folders of their
own: each draws its figures from a small table, and refuses a wrong command line (exit 2),
a missing file, a table without rows, a broken JSON file and a missing field with one line
naming the file or the field (exit 1)."""
import json
import os
import subprocess
import sys
import tempfile

BIN = sys.argv[1]


def run(script, *args):
    return subprocess.run(["/usr/bin/python3", os.path.join(BIN, script), *args], capture_output=True, text=True)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def expect_error(script, folder, named):
    r = run(script, folder)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 1, (script, r.returncode, r.stderr)
    assert len(lines) == 1 and lines[0].startswith(f"{script}: error: ") and named in lines[0], (script, r.stderr)


def main():
    d = tempfile.mkdtemp(prefix="plot_scripts_test_")
    # plot_comparison.py: one protocol, two controllers.
    cmp_dir = os.path.join(d, "cmp")
    os.mkdir(cmp_dir)
    columns = ["protocol", "controller", "scenes", "success_rate", "time_to_unveil_mean_s", "path_length_mean",
               "max_roll_change", "collision_run_share"]
    write(os.path.join(cmp_dir, "comparison.csv"),
          ",".join(columns) + "\nvine,paper,2,0.5,1.2,0.8,0.3,0.5\nvine,unveil+,2,1,0.9,1.1,0.2,0\n")
    r = run("plot_comparison.py", cmp_dir)
    assert r.returncode == 0, r.stderr
    assert os.path.getsize(os.path.join(cmp_dir, "comparison.png")) > 0
    # plot_study.py: two scenes.
    st = os.path.join(d, "study")
    os.mkdir(st)
    write(os.path.join(st, "scenes.csv"), "seed,initial_visible,final_visible,duration_s\n1,0.5,1,2\n2,0.4,0.9,3\n")
    summary = {"parameters": {"t_max": 8}, "scenes": 2, "initial_visible_mean": 0.45,
               "final_visible_mean": 0.95, "success_rate": 0.5, "duration_mean_s": 2.5, "unsettled": 0}
    write(os.path.join(st, "summary.json"), json.dumps(summary))
    expect_error("plot_study.py", st, "no field 'protocol'")
    summary["parameters"].update({"protocol": "paper", "obstacle_radius": 0.05, "fov": "none"})
    write(os.path.join(st, "summary.json"), json.dumps(summary))
    r = run("plot_study.py", st)
    assert r.returncode == 0, r.stderr
    for name in ("initial_visible.png", "final_visible.png", "duration.png"):
        assert os.path.getsize(os.path.join(st, name)) > 0, name
    # The errors.
    for script in ("plot_comparison.py", "plot_study.py", "plot_run.py"):
        r = run(script)
        assert r.returncode == 2 and r.stderr.strip() == f"usage: {script} DIR", (script, r.stderr)
    missing = os.path.join(d, "missing")
    expect_error("plot_run.py", missing, os.path.join(missing, "run.csv"))
    write(os.path.join(cmp_dir, "comparison.csv"), ",".join(columns) + "\n")
    expect_error("plot_comparison.py", cmp_dir, "comparison.csv has no rows")
    write(os.path.join(st, "summary.json"), "{broken")
    expect_error("plot_study.py", st, os.path.join(st, "summary.json"))
    print("plot_scripts_test: ok")


if __name__ == "__main__":
    main()
