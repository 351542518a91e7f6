"""Ablation of the default (robust) control mode, docs/control_design.md.

``nice -n 10 .venv/bin/python tools/control_ablation.py`` flies each variant of the mode on a
fixed set of cases: the harsh scenario as shipped (seeds 1-3) and the hard cases of the
robustness grid listed in CASES (plants that are not the model, thrust scale 0.85, 30 % loss,
mostly thruster lag 0.2 s, one-way delay 0-0.5 s, current 0.2-0.4 m/s), on two worker
processes.
"""
from __future__ import annotations

import sys
from dataclasses import replace
from multiprocessing import Pool

from g500_onshore.params import load_controller, load_mission, load_scenario
from g500_onshore.sim.loop import simulate_mission

H = {"plant.thruster_time_constant": 0.2, "plant.thrust_scale": 0.85, "link.loss": 0.3}
P = "plants/perturbed_{}.yaml"
CASES = [
    ("harsh s1", {}), ("harsh s2", {"seed": 2}), ("harsh s3", {"seed": 3}),
    ("previous, 0.15 s, 0.2 m/s", {**H, "plant.coefficients": "previous", "link.delay": 0.15,
                                   "current.speed": 0.2, "current.direction_deg": 90.0}),
    ("perturbed 1, 0.15 s, 0.2 m/s", {**H, "plant.coefficients": P.format(1), "link.delay": 0.15,
                                      "current.speed": 0.2, "current.direction_deg": 90.0}),
    ("previous, 0.3 s, 0.2 m/s", {**H, "plant.coefficients": "previous", "link.delay": 0.3,
                                  "current.speed": 0.2, "current.direction_deg": 180.0}),
    ("perturbed 2, 0.3 s, 0.2 m/s", {**H, "plant.coefficients": P.format(2), "link.delay": 0.3,
                                     "current.speed": 0.2, "current.direction_deg": 90.0}),
    ("previous, 0.5 s, no current", {**H, "plant.coefficients": "previous", "link.delay": 0.5}),
    ("perturbed 4, 0.5 s, 0.2 m/s", {**H, "plant.coefficients": P.format(4), "link.delay": 0.5,
                                     "current.speed": 0.2, "current.direction_deg": 270.0}),
    ("previous, 0 s, 0.4 m/s", {**H, "plant.coefficients": "previous", "link.delay": 0.0,
                                "current.speed": 0.4, "current.direction_deg": 90.0}),
    ("perturbed 1, 0.15 s, 0.4 m/s", {**H, "plant.coefficients": P.format(1), "link.delay": 0.15,
                                      "current.speed": 0.4, "current.direction_deg": 0.0}),
    ("perturbed 3, 0.15 s, 0.2 m/s along", {**H, "plant.coefficients": P.format(3), "link.delay": 0.15,
                                            "current.speed": 0.2, "current.direction_deg": 180.0}),
    ("perturbed 2, 0.5 s, 0.4 m/s", {**H, "plant.coefficients": P.format(2), "link.delay": 0.5,
                                     "current.speed": 0.4, "current.direction_deg": 180.0}),
    ("perturbed 3, 0.3 s, 0.4 m/s", {**H, "plant.coefficients": P.format(3), "link.delay": 0.3,
                                     "current.speed": 0.4, "current.direction_deg": 180.0}),
    ("own model, 0.5 s, 0.4 m/s", {**H, "link.delay": 0.5, "current.speed": 0.4, "current.direction_deg": 90.0}),
    # the grid's slowest mission: heavy surge drag (X_uu x1.7), weak thrust, a head current on half the lanes
    ("perturbed 4, no lag, 0 s, 0.4 m/s head", {**H, "plant.thruster_time_constant": 0.0, "seed": 2,
                                                "plant.coefficients": P.format(4), "link.delay": 0.0,
                                                "current.speed": 0.4, "current.direction_deg": 180.0}),
]
VARIANTS = {
    "default (robust)": {},
    "no prediction (control on the filter's estimate)": {"prediction": {"enabled": False}},
    "no disturbance estimate": {"prediction": {"observer_time_constant": 0.0}},
    "no disturbance feed-forward": {"disturbance_feedforward": False},
    "no crab into the current": {"crab_into_disturbance": False},
    "no delay scheduling of the bandwidth": {"delay_phase": 0.0},
    "Table 3 bandwidths (position/depth 0.45 rad/s)": {"bandwidth_position": 0.45, "bandwidth_depth": 0.45},
    "along share 1.0 (the along force may take all the thrust left)": {"along_share": 1.0},
    "paper mode (the article's scheme)": None,
}


def run(args):
    variant, case = args
    sc = load_scenario("harsh", case)
    if variant is None:
        sc = replace(sc, mode="paper")
        c = load_controller(mode="paper")
    else:
        over = {}
        for k, v in variant.items():          # {"prediction": {"enabled": False}} -> dotted keys
            if isinstance(v, dict):
                over.update({f"modes.pathframe.{k}.{kk}": vv for kk, vv in v.items()})
            else:
                over[f"modes.pathframe.{k}"] = v
        c = load_controller(mode="pathframe", overrides=over)
    s = simulate_mission(load_mission(), sc, controller=c).summary
    return s["rmse"], s["depth_rmse"], s["mission_time"], s["completed"], s["saturation_share"]


def main() -> int:
    names = [a for a in sys.argv[1:] if a in VARIANTS] or list(VARIANTS)
    extra = [a for a in sys.argv[1:] if "=" in a]
    if extra:                                   # ad-hoc variant: key=value (prediction.x=value)
        import yaml
        v: dict = {}
        for a in extra:
            k, val = a.split("=", 1)
            if k.startswith("prediction."):
                v.setdefault("prediction", {})[k.split(".", 1)[1]] = yaml.safe_load(val)
            else:
                v[k] = yaml.safe_load(val)
        VARIANTS[" ".join(extra)] = v
        names = [" ".join(extra)]
    with Pool(2) as pool:
        for name in names:
            rows = pool.map(run, [(VARIANTS[name], c) for _, c in CASES])
            nominal = [r[0] for r in rows[:3]]
            hard = rows[3:]
            print(f"| {name} | {sum(nominal) / 3:.3f} | {max(r[0] for r in hard):.3f} | "
                  f"{sorted(r[0] for r in hard)[len(hard) // 2]:.3f} | {max(r[1] for r in rows):.3f} | "
                  f"{max(r[2] for r in rows):.0f} | {sum(not r[3] for r in rows)} | "
                  f"{max(r[4] for r in rows):.2f} |", flush=True)
            for (cname, _), r in zip(CASES, rows):
                print(f"    {cname:32s} rmse {r[0]:.3f} depth {r[1]:.3f} t {r[2]:.0f} done {r[3]} sat {r[4]:.2f}",
                      file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
