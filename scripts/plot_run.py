#!/usr/bin/python3
"""Figures of an unveil-experiment run, like the paper's Figs. 5-7.

    /usr/bin/python3 plot_run.py DIR

reads DIR/run.csv and DIR/run.json and writes DIR/path.png (the camera path
in 3D), DIR/visible.png (visible OOI points over time), DIR/roi.png (the
distance to the ROI centre and the orientation error theta over time) and,
where the run has them, DIR/clearance.png (the arm's smallest clearance to
each object class over time, with the safety filter's map clearance and
margin) and DIR/robot.png (the arm's collision bodies at the start).
DIR/initial.png and DIR/final.png are written by unveil-experiment itself.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import plot_input  # noqa: E402  (beside this script)


def main(argv):
    return plot_input.run("plot_run.py", argv, plot)


def plot(out):
    rows = plot_input.read_rows(out / "run.csv")
    run = plot_input.read_json(out / "run.json")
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
    wrote = ["path.png", "visible.png", "roi.png"]
    classes = [c for c in ("leaf", "rigid", "fruit", "ooi", "env", "self") if rows[0].get("clearance_" + c, "") != ""]
    if classes:
        fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=120)
        for c in classes:
            ax.plot(t, col("clearance_" + c), label=c)
        if rows[0].get("safety_map_clearance", "") != "":
            mapped = [float(r["safety_map_clearance"]) for r in rows]
            ax.plot(t, [m if m != float("inf") else float("nan") for m in mapped], color="black", linestyle="--",
                    linewidth=0.8, label="map (filter)")
            ax.axhline(run["parameters"]["safety"]["margin"], color="gray", linestyle=":", label="margin")
        ax.axhline(0.0, color="red", linewidth=0.6)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("smallest clearance (m)")
        ax.set_ylim(bottom=min(-0.01, min(min(col("clearance_" + c)) for c in classes)), top=0.5)
        ax.set_title("Clearance of the arm and camera to each object class", fontsize=10)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(out / "clearance.png")
        plt.close(fig)
        wrote.append("clearance.png")
    if "robot_bodies" in run:
        wrote.append(plot_robot(run, out / "robot.png"))
    print(f"plot_run.py: wrote {out}/" + ", ".join(wrote))
    return 0


def plot_robot(run, path):
    """The collision bodies (capsules as their outlines, the camera box as its
    edges) over the arm's joint chain, seen from two sides."""
    import numpy as np

    fig = plt.figure(figsize=(9, 4.5), dpi=120)
    origins = np.array(run["link_origins"])
    for k, (elev, azim) in enumerate(((20, -60), (10, 30))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.plot(origins[:, 0], origins[:, 1], origins[:, 2], "k.-", linewidth=1, label="DH frames")
        for body in run["robot_bodies"]:
            if body["shape"] == "capsule":
                a, b, r = np.array(body["a"]), np.array(body["b"]), body["radius"]
                axis = b - a
                n = np.linalg.norm(axis)
                u = axis / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])
                p = np.cross(u, [1.0, 0.0, 0.0])
                if np.linalg.norm(p) < 1e-6:
                    p = np.cross(u, [0.0, 1.0, 0.0])
                p /= np.linalg.norm(p)
                q = np.cross(u, p)
                th = np.linspace(0, 2 * np.pi, 24)
                for end in (a, b):
                    ring = end[:, None] + r * (np.outer(p, np.cos(th)) + np.outer(q, np.sin(th)))
                    ax.plot(ring[0], ring[1], ring[2], linewidth=0.7)
                for ang in (0, np.pi / 2, np.pi, 3 * np.pi / 2):
                    off = r * (p * np.cos(ang) + q * np.sin(ang))
                    line = np.array([a + off - r * u, b + off + r * u]).T
                    ax.plot(line[0], line[1], line[2], linewidth=0.5, color="gray")
                ax.text(*((a + b) / 2), body["name"], fontsize=6)
            else:
                c, axes, h = np.array(body["center"]), np.array(body["axes"]), np.array(body["half_extents"])
                corners = [c + sx * h[0] * axes[0] + sy * h[1] * axes[1] + sz * h[2] * axes[2]
                           for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
                for i in range(8):
                    for j in range(i + 1, 8):
                        if bin(i ^ j).count("1") == 1:
                            e = np.array([corners[i], corners[j]]).T
                            ax.plot(e[0], e[1], e[2], color="red", linewidth=0.8)
                ax.text(*c, body["name"], fontsize=6)
        pts = np.vstack([origins] + [np.array([b.get("a", b.get("center")), b.get("b", b.get("center"))])
                                      for b in run["robot_bodies"]])
        mid, span = (pts.max(0) + pts.min(0)) / 2, (pts.max(0) - pts.min(0)).max() / 2 + 0.1
        ax.set_xlim(mid[0] - span, mid[0] + span)
        ax.set_ylim(mid[1] - span, mid[1] + span)
        ax.set_zlim(mid[2] - span, mid[2] + span)
        ax.view_init(elev=elev, azim=azim)
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("y (m)", fontsize=7)
        ax.set_zlabel("z (m)", fontsize=7)
        ax.tick_params(labelsize=6)
    fig.suptitle("The UR5e's collision bodies at the start joints (capsules; the camera a box)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path.name


if __name__ == "__main__":
    sys.exit(main(sys.argv))
