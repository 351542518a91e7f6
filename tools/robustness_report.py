"""Tables and plots of a robustness grid's results (the results.csv of `g500 campaign`) for
docs/robustness.md: ``.venv/bin/python tools/robustness_report.py runs/subgrid.csv docs``."""
from __future__ import annotations

import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BARS = (("delay <= 0.15 s and current <= 0.2 m/s", 0.10, lambda d, c: d <= 0.15 and c <= 0.2),
        ("delay <= 0.3 s and current <= 0.3 m/s", 0.15, lambda d, c: d <= 0.3 and c <= 0.3),
        ("delay 0.5 s or current 0.4 m/s", 0.30, lambda d, c: d >= 0.5 or c >= 0.4))


def _flat(row: dict) -> dict:
    """A grid key whose values are mappings (``current: {speed, direction_deg}``) is one JSON
    cell in results.csv: spread it into dotted columns (``current.speed``)."""
    import json

    out = dict(row)
    for k, v in row.items():
        if isinstance(v, str) and v.startswith("{"):
            try:
                d = json.loads(v)
            except ValueError:
                continue
            out.update({f"{k}.{kk}": vv for kk, vv in d.items()})
    return out


def main(path: str, out: str, nominal: float) -> int:
    rows = [_flat(r) for r in csv.DictReader(open(path))]
    bad = [r for r in rows if r["error"]]
    rows = [r for r in rows if not r["error"]]
    f = lambda r, k: float(r[k])  # noqa: E731
    print(f"{len(rows)} runs ({len(bad)} errors), nominal mission {nominal:.0f} s\n")
    print("| class | runs | bar | worst RMSE [m] | median [m] | runs over the bar | all finished within 2x nominal |")
    print("|---|---|---|---|---|---|---|")
    for label, bar, sel in BARS:
        cls = [r for r in rows if sel(f(r, "link.delay"), f(r, "current.speed"))]
        rm = sorted(f(r, "rmse") for r in cls)
        late = sum(1 for r in cls if r["completed"].lower() != "true" or f(r, "mission_time") > 2 * nominal)
        print(f"| {label} | {len(cls)} | <= {bar} m | {rm[-1]:.3f} | {rm[len(rm) // 2]:.3f} | "
              f"{sum(v > bar for v in rm)} | {'yes' if late == 0 else f'no ({late})'} |")
    print(f"\nworst depth RMS {max(f(r, 'depth_rmse') for r in rows):.3f} m; longest mission "
          f"{max(f(r, 'mission_time') for r in rows):.0f} s; all completed: "
          f"{all(r['completed'].lower() == 'true' for r in rows)}; saturation share median "
          f"{np.median([f(r, 'saturation_share') for r in rows]):.3f}, max "
          f"{max(f(r, 'saturation_share') for r in rows):.2f}\n")
    delays = sorted({f(r, "link.delay") for r in rows})
    speeds = sorted({f(r, "current.speed") for r in rows})
    print("Worst / median cross-track RMSE [m] per one-way delay (rows) and current speed (columns), "
          "over plants, lag/scale, loss and directions:\n")
    print("| delay \\ current | " + " | ".join(f"{c:g} m/s" for c in speeds) + " |")
    print("|---|" + "---|" * len(speeds))
    grid = np.zeros((len(delays), len(speeds)))
    for i, d in enumerate(delays):
        cells = []
        for j, c in enumerate(speeds):
            rm = sorted(f(r, "rmse") for r in rows if f(r, "link.delay") == d and f(r, "current.speed") == c)
            grid[i, j] = rm[-1]
            cells.append(f"{rm[-1]:.3f} / {rm[len(rm) // 2]:.3f}")
        print(f"| {d:g} s | " + " | ".join(cells) + " |")
    plants = sorted({r["plant.coefficients"] for r in rows})
    print("\nPer plant: worst RMSE [m], worst depth RMS [m], highest saturation share, longest mission [s]:\n")
    print("| plant | runs | worst RMSE | worst depth RMS | saturation max | longest mission |")
    print("|---|---|---|---|---|---|")
    by_plant = defaultdict(list)
    for r in rows:
        by_plant[r["plant.coefficients"]].append(r)
    for p in plants:
        rs = by_plant[p]
        print(f"| {p} | {len(rs)} | {max(f(r, 'rmse') for r in rs):.3f} | {max(f(r, 'depth_rmse') for r in rs):.3f} | "
              f"{max(f(r, 'saturation_share') for r in rs):.2f} | {max(f(r, 'mission_time') for r in rs):.0f} |")
    outd = Path(out)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    im = ax.imshow(grid, cmap="viridis", origin="lower")
    ax.set_xticks(range(len(speeds)), [f"{c:g}" for c in speeds])
    ax.set_yticks(range(len(delays)), [f"{d:g}" for d in delays])
    ax.set_xlabel("current speed [m/s]")
    ax.set_ylabel("one-way link delay [s]")
    for i in range(len(delays)):
        for j in range(len(speeds)):
            ax.text(j, i, f"{grid[i, j]:.3f}", ha="center", va="center", color="w")
    ax.set_title("worst cross-track RMSE [m] over the sub-grid")
    fig.colorbar(im)
    fig.tight_layout()
    fig.savefig(outd / "robustness_worst_rmse.png", dpi=90)
    fig, ax = plt.subplots(figsize=(7, 4))
    data = [[f(r, "rmse") for r in by_plant[p]] for p in plants]
    ax.boxplot(data, whis=(0, 100))
    ax.set_xticks(range(1, len(plants) + 1), [Path(p).stem.replace("perturbed_", "pert. ") for p in plants])
    ax.axhline(0.10, ls="--", c="g", lw=0.8)
    ax.axhline(0.15, ls="--", c="orange", lw=0.8)
    ax.axhline(0.30, ls="--", c="r", lw=0.8)
    ax.set_ylabel("cross-track RMSE [m]")
    ax.set_title("RMSE per plant (whiskers: min-max); bars 0.10 / 0.15 / 0.30 m")
    fig.tight_layout()
    fig.savefig(outd / "robustness_per_plant.png", dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], float(sys.argv[3]) if len(sys.argv) > 3 else 178.0))
