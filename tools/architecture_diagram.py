"""Draw docs/img/architecture.svg: the spine (one control cycle shared by the bridge and the
headless simulator) and the packages with what may import what (docs/architecture.md).

    .venv/bin/python tools/architecture_diagram.py      # rewrites docs/img/architecture.svg
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.fonttype"] = "none"      # text stays text: small, searchable
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "docs" / "img" / "architecture.svg"

SPINE = [("navigation\nmessage", "NavSts"), ("filter", "gnc/navigation"), ("guidance", "gnc/guidance"),
         ("control", "gnc/control"), ("allocation", "vehicle/thrusters"), ("arbiter", "gnc/arbiter"),
         ("setpoints", "Setpoints")]

#: (name, role, row, column span start, span width); rows from the top.
LAYERS = [
    [("cli/", "g500 commands: argparse,\nprinting, exit codes"), ("ros/", "thin nodes, convert,\ndemo, monitor"),
     ("bench/", "make bench figures;\nnothing imports it")],
    [("sim/", "headless closed loop,\ncampaigns (pool | Dask)"), ("trials/", "bag I/O, analysis,\nreport, identification")],
    [("gnc/", "coverage, guidance, control, navigation,\narbiter, cycle.py (the spine)")],
    [("vehicle/", "model, thrusters, sensors,\nlink, COLA2 watchdog")],
    [("params/", "config/*.yaml, validated,\ndotted-key overrides"), ("records.py", "NavSample, Command,\nProgress, enums, JSON"),
     ("geometry.py", "wrap, Eq. 14 course,\nEq. 16 cross-track"), ("interfaces/", "cola2_msgs .msg,\nrospy / rosbags types")],
]

BLUE, GREEN, GREY, ORANGE = "#dbe8f6", "#e3f1dc", "#eeeeee", "#fbe6cf"


def box(ax, x, y, w, h, title, sub="", color=GREY, fs=10):
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.02,rounding_size=0.08",
                                fc=color, ec="#555555", lw=1.0))
    ax.text(x + w / 2, y + h * (0.64 if sub else 0.5), title, ha="center", va="center", fontsize=fs,
            fontweight="bold", family="DejaVu Sans")
    if sub:
        ax.text(x + w / 2, y + h * 0.3, sub, ha="center", va="center", fontsize=7.5, color="#333333",
                family="DejaVu Sans")


def arrow(ax, a, b, color="#333333", style="-|>", lw=1.2, ls="-"):
    ax.add_patch(FancyArrowPatch(a, b, arrowstyle=style, mutation_scale=11, color=color, lw=lw, linestyle=ls,
                                 shrinkA=2, shrinkB=2))


def main() -> None:
    fig, ax = plt.subplots(figsize=(11.5, 9.2))
    ax.set_xlim(0, 14)
    ax.set_ylim(0, 11.6)
    ax.axis("off")

    # --- the spine ------------------------------------------------------------------------
    ax.text(0.2, 11.25, "The spine: one control cycle (gnc/cycle.py, pure: inputs + now -> setpoints + progress)",
            fontsize=11, fontweight="bold", family="DejaVu Sans")
    ax.add_patch(FancyBboxPatch((1.65, 9.0), 10.7, 1.75, boxstyle="round,pad=0.02,rounding_size=0.1",
                                fc="none", ec="#3a6ea5", lw=1.3, ls="--"))
    ax.text(7.0, 10.55, "ControlCycle.step(now)", ha="center", fontsize=8.5, color="#3a6ea5", family="DejaVu Sans")
    w, h, gap, x0, y0 = 1.55, 1.0, 0.38, 0.05, 9.25
    for i, (title, sub) in enumerate(SPINE):
        color = ORANGE if i in (0, len(SPINE) - 1) else BLUE
        box(ax, x0 + i * (w + gap), y0, w, h, title, sub, color, fs=9)
        if i:
            arrow(ax, (x0 + i * (w + gap) - gap, y0 + h / 2), (x0 + i * (w + gap), y0 + h / 2))
    # the two callers
    box(ax, 1.6, 7.45, 4.6, 0.85, "onshore bridge", "ros/onshore_node.py: timer at 10 Hz, rospy", GREEN, fs=9.5)
    box(ax, 7.8, 7.45, 4.6, 0.85, "headless simulator", "sim/loop.py: simulated time, no ROS", GREEN, fs=9.5)
    arrow(ax, (3.9, 8.3), (5.2, 9.0))
    arrow(ax, (10.1, 8.3), (8.8, 9.0))
    ax.text(7.0, 8.55, "both call the same cycle", ha="center", fontsize=8.5, style="italic", family="DejaVu Sans")

    # --- packages and imports ---------------------------------------------------------------
    ax.text(0.2, 6.75, "Packages (src/g500_onshore/); an arrow: may import. Nothing below ros/ imports rospy.",
            fontsize=11, fontweight="bold", family="DejaVu Sans")
    row_y = [5.45, 4.15, 2.85, 1.55, 0.1]
    row_h = 0.95
    colors = [GREEN, BLUE, BLUE, BLUE, GREY]
    centers: list[list[tuple[float, float]]] = []
    for r, row in enumerate(LAYERS):
        n = len(row)
        total = 13.4
        bw = (total - 0.3 * (n - 1)) / n if n > 1 else 6.0
        xs = [0.3 + k * (bw + 0.3) for k in range(n)] if n > 1 else [7.0 - bw / 2]
        centers.append([])
        for (title, sub), x in zip(row, xs):
            box(ax, x, row_y[r], bw, row_h, title, sub, colors[r], fs=10)
            centers[-1].append((x + bw / 2, row_y[r]))
    # top row -> trials
    for cx, cy in centers[0]:
        arrow(ax, (cx, cy), (7.0, row_y[1] + row_h))
    for r in (1, 2):
        arrow(ax, (7.0, row_y[r]), (7.0, row_y[r + 1] + row_h))
    for cx, _ in centers[4]:
        arrow(ax, (7.0, row_y[3]), (cx, row_y[4] + row_h))
    ax.text(13.7, 3.0, "each layer may also\nimport any layer\nbelow it, never\none above it",
            ha="right", va="center", fontsize=8, color="#444444", family="DejaVu Sans")
    fig.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, format="svg", metadata={"Date": None})
    if len(__import__("sys").argv) > 1:                 # a PNG preview where asked: tools/... PATH.png
        fig.savefig(__import__("sys").argv[1], dpi=80)
    plt.close(fig)
    print(OUT)


if __name__ == "__main__":
    main()
