"""Ablation of the pathframe control mode (docs/control_design.md): run with .venv/bin/python."""
from dataclasses import replace
from g500_onshore.params import load_controller, load_mission, load_scenario
from g500_onshore.trials.simulate import simulate_mission
m = load_mission()
sc = load_scenario('harsh')
base = load_controller(mode='pathframe')
variants = {
  'pathframe (default)': {},
  'no cross-track integral': {'cross_track_ki': 0.0},
  'no buoyancy feed-forward': {'buoyancy_feedforward': False},
  'no depth integral': {'depth_ki': 0.0},
  'no speed integral': {'speed_ki': 0.0},
  'cruise 0.8 m/s': {'cruise_speed': 0.8},
}
for name, ov in variants.items():
    c = replace(base, extra={**base.extra, **ov})
    rows=[]
    for seed in (1,2,3):
        s = simulate_mission(m, replace(sc, seed=seed), controller=c).summary
        rows.append(s)
    import statistics as st
    print(f"{name:28s} rmse {st.mean(r['rmse'] for r in rows):.4f}  max {max(r['max_abs'] for r in rows):.3f}  depth_rmse {st.mean(r['depth_rmse'] for r in rows):.3f}  time {st.mean(r['mission_time'] for r in rows):.1f}  done {all(r['completed'] for r in rows)}")
for mode in ('paper',):
    rows=[simulate_mission(m, replace(sc, seed=seed, mode='paper')).summary for seed in (1,2,3)]
    import statistics as st
    print(f"{'paper mode':28s} rmse {st.mean(r['rmse'] for r in rows):.4f}  max {max(r['max_abs'] for r in rows):.3f}  depth_err_mean {st.mean(r['depth_error_mean'] for r in rows):.3f}  time {st.mean(r['mission_time'] for r in rows):.1f}")
