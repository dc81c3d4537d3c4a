# A random forest (as scenarios/random_forest.yaml: drawn from `seed`, clear corridor, the
# paper's noise) whose wind has seeded 1 - cos gusts on top of the drawn mean
# (wind.model: gusts; docs/model.md, "Wind"): gusts of 1 m/s^2 peak lasting 2 s, every 5 s on
# average, each in a random horizontal direction. For Monte Carlo:
#   quadmpc sweep scenarios/gusty_forest.yaml --seeds 1..200 --jobs 2 --out runs/gusty
name: gusty_forest
seed: 3
duration: 30
noise:
  position_std: 0.05      # [m]
  other_std: 0.001        # [m/s, rad, rad/s]
observer:
  design: decoupled
controller:
  tilt_compensation: true
wind:
  model: gusts
  gusts:
    amplitude: 1.0        # [m/s^2] peak
    duration: 2.0         # [s]
    interval: 5.0         # [s] mean gap between gusts
forest:
  enabled: true
  wind: [0, 1]            # [m/s^2] mean wind, horizontal, random direction
