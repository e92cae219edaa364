#!/usr/bin/python3
"""The chart of an unveil-study --compare run.

    python3 plot_comparison.py DIR

reads DIR/comparison.csv and writes DIR/comparison.png: per protocol, each
controller's success rate, mean time to unveil, mean camera path, largest
roll change, and the share of its runs with a collision (the arm's
protocols; docs/collisions.md).
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import plot_input  # noqa: E402  (beside this script)


def main(argv):
    return plot_input.run("plot_comparison.py", argv, plot)


def plot(out):
    rows = plot_input.read_rows(out / "comparison.csv")
    protocols = list(dict.fromkeys(r["protocol"] for r in rows))
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    panels = [("success_rate", "success rate (%)", 100.0),
              ("time_to_unveil_mean_s", "mean time to unveil (s)", 1.0),
              ("path_length_mean", "mean camera path (m)", 1.0),
              ("max_roll_change", "largest roll change (deg)", 180.0 / math.pi),
              ("collision_run_share", "runs with a collision (%)", 100.0)]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.0 * len(panels), 3.4))
    width = 0.8 / max(1, len(controllers))
    for ax, (column, label, scale) in zip(axes, panels):
        for k, controller in enumerate(controllers):
            values = []
            for protocol in protocols:
                match = [r for r in rows if r["protocol"] == protocol and r["controller"] == controller]
                # A cell not run (mts, nbv on the paper's protocols) or a
                # missing value (no scene unveiled): no bar.
                cell = match[0].get(column, "") if match else ""
                values.append(float(cell) * scale if cell != "" else math.nan)
            xs = [i + (k - (len(controllers) - 1) / 2) * width for i in range(len(protocols))]
            ax.bar(xs, values, width, label=controller)
        ax.set_xticks(range(len(protocols)))
        ax.set_xticklabels(protocols, fontsize=8)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    scenes = rows[0]["scenes"] if rows else "?"
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(controllers), fontsize=8, bbox_to_anchor=(0.5, 0.92))
    fig.suptitle(f"unveil-study --compare ({scenes} scenes per cell)")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.84))
    fig.savefig(out / "comparison.png", dpi=110)
    print(f"plot_comparison.py: wrote {out / 'comparison.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
