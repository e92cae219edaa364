#!/usr/bin/python3
"""Histograms of an unveil-study run, like the paper's Fig. 4.

    python3 plot_study.py DIR

reads DIR/scenes.csv and DIR/summary.json and writes DIR/initial_visible.png,
DIR/final_visible.png and DIR/duration.png. Any old run can be re-plotted.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import plot_input  # noqa: E402  (beside this script)


def main(argv):
    return plot_input.run("plot_study.py", argv, plot)


def plot(out):
    rows = plot_input.read_rows(out / "scenes.csv")
    summary = plot_input.read_json(out / "summary.json")
    params = summary["parameters"]
    if "start" in params:
        start = params["start"]
        subtitle = (f"protocol {params['protocol']} (camera), {summary['scenes']} scenes, start "
                    f"{start['distance_min']}-{start['distance_max']} m within {start['angle_max']} deg")
    elif params["protocol"].startswith("vine"):
        subtitle = (f"protocol {params['protocol']} (camera), {summary['scenes']} scenes, "
                    f"leaf jitter {params['leaf_jitter']} m")
    else:
        subtitle = (f"protocol {params['protocol']}, {summary['scenes']} scenes, "
                    f"obstacle radius {params['obstacle_radius']} m, fov {params['fov']}")
    pct_bins = [10 * i for i in range(11)]

    def hist(values, bins, xlabel, title, name, note=""):
        fig, ax = plt.subplots(figsize=(5, 3.6), dpi=120)
        ax.hist(values, bins=bins, color="#3b7dd8", edgecolor="white")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("scenes")
        ax.set_title(title + (f"\n{note}" if note else ""), fontsize=10)
        fig.text(0.5, 0.005, subtitle, ha="center", fontsize=7, color="#555555")
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        fig.savefig(out / name)
        plt.close(fig)

    initial = [100 * float(r["initial_visible"]) for r in rows]
    final = [100 * float(r["final_visible"]) for r in rows]
    duration = [float(r["duration_s"]) for r in rows]
    hist(initial, pct_bins, "visible OOI at start (%)", "Initial visibility",
         "initial_visible.png", f"mean {100 * summary['initial_visible_mean']:.1f} %")
    hist(final, pct_bins, "visible OOI at the end (%)", "Final visibility",
         "final_visible.png",
         f"mean {100 * summary['final_visible_mean']:.1f} %, "
         f"success {100 * summary['success_rate']:.0f} %")
    t_max = float(params["t_max"])
    hist(duration, 20, "duration of motion (s)", "Duration", "duration.png",
         f"mean {summary['duration_mean_s']:.2f} s, unsettled {summary['unsettled']} "
         f"(at t_max = {t_max:g} s)")
    print(f"plot_study.py: wrote {out}/initial_visible.png, final_visible.png, duration.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
