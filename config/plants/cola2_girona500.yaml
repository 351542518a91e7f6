# COLA2's own Girona500 simulation model (its dynamics configuration; SPEC 12): the article's
# "previous work" coefficients (Table 2), mass 180 kg (Table 1) with 182 kg of buoyancy,
# thrusters of up to 100 N with a first-order lag of 0.1 s. COLA2 integrates it at 0.05 s,
# the headless loop's step (sim/loop.py; sim_vehicle_node: ~dt 0.05 to match).
# A scenario names it: plant: {model: cola2_girona500} (its own keys override these).
name: cola2_girona500
plant:
  coefficients: previous
  buoyancy_mass: 182.0
  max_thrust: 100.0
  thruster_time_constant: 0.1
