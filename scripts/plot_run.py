#!/usr/bin/python3
"""Figures of an unveil-experiment run, like the paper's Figs. 5-7.

    /usr/bin/python3 plot_run.py DIR

reads DIR/run.csv and DIR/run.json and writes DIR/path.png (the camera path
in 3D), DIR/visible.png (visible OOI points over time) and DIR/roi.png (the
distance to the ROI centre and the orientation error theta over time).
DIR/initial.png and DIR/final.png are written by unveil-experiment itself.
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 2:
        print("usage: plot_run.py DIR", file=sys.stderr)
        return 2
    out = Path(argv[1])
    try:
        with open(out / "run.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        run = json.loads((out / "run.json").read_text())
    except (OSError, ValueError) as e:
        print(f"plot_run.py: error: {e}", file=sys.stderr)
        return 1
    if not rows:
        print(f"plot_run.py: error: {out / 'run.csv'} has no rows", file=sys.stderr)
        return 1
    col = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    t = col("t")
    frames = [r for r in rows if r["new_frame"] == "1"]
    tf = [float(r["t"]) for r in frames]

    fig = plt.figure(figsize=(5.5, 4.5), dpi=120)
    ax = fig.add_subplot(projection="3d")
    ax.plot(col("px"), col("py"), col("pz"), color="#3b7dd8", label="camera path")
    ax.scatter([float(rows[0]["px"])], [float(rows[0]["py"])], [float(rows[0]["pz"])], color="green", label="start")
    ax.scatter([float(rows[-1]["px"])], [float(rows[-1]["py"])], [float(rows[-1]["pz"])], color="red", label="end")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("Path of the in-hand camera", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "path.png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 3.4), dpi=120)
    ax.plot(tf, [int(r["n_ooi"]) for r in frames], drawstyle="steps-post", label="OOI points in the cloud")
    ax.plot(tf, [int(r["segmented_ooi_px"]) for r in frames], drawstyle="steps-post", linestyle="--",
            label="segmented OOI pixels")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("visible OOI points")
    ax.set_title("Number of visible points during the experiment", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "visible.png")
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(5.5, 4.6), dpi=120, sharex=True)
    a1.plot(t, col("dist_roi"), label="distance to the ROI centre")
    a1.axhline(run["parameters"]["roi_radius"], color="gray", linestyle=":", label="ROI radius")
    a1.set_ylabel("m")
    a1.legend(fontsize=8)
    a2.plot(t, col("theta"), color="#d8553b", label="orientation error theta")
    a2.set_ylabel("rad")
    a2.set_xlabel("t (s)")
    a2.legend(fontsize=8)
    a1.set_title("Distance from the ROI centre and centring error", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "roi.png")
    plt.close(fig)
    print(f"plot_run.py: wrote {out}/path.png, visible.png, roi.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
