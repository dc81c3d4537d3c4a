# A random forest (as scenarios/random_forest.yaml: drawn from `seed`, clear corridor, the
# paper's noise) whose wind is Dryden turbulence on top of the drawn mean (wind.model: dryden;
# docs/model.md, "Wind"): air velocity std 0.8 m/s along and across the mean wind and 0.4 m/s
# vertically (light to moderate, above the defaults' 0.5 and 0.25), the low-altitude length
# scales, carried past at 3 m/s (time scales L / V of 7.7 s and 1 s), felt through a linear drag
# of 0.53 1/s: accelerations with std about 0.42 m/s^2 horizontally and 0.21 m/s^2 vertically.
# For Monte Carlo:
#   quadmpc sweep scenarios/turbulent_forest.yaml --seeds 1..200 --jobs 2 --out runs/turbulent
name: turbulent_forest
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
  model: dryden
  dryden:
    intensity: [0.8, 0.8, 0.4]      # [m/s] sigma_u, sigma_v, sigma_w
    length_scale: [23, 23, 3]       # [m] L_u, L_v, L_w
    airspeed: 3.0                   # [m/s] speed of the frozen turbulence past the vehicle
    drag_coefficient: 0.53          # [1/s] acceleration per air velocity
forest:
  enabled: true
  wind: [0, 1]            # [m/s^2] mean wind, horizontal, random direction
