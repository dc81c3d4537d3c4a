# A moving random forest per seed: random_forest.yaml with every cylinder moving at a speed
# uniform in [0, 0.3] m/s in a random direction (forest.speed). The corridor is clear at t = 0
# only; the cylinders then drift across it. Monte Carlo: scripts/monte_carlo_moving.sh.
#   quadmpc sweep scenarios/moving_forest.yaml --seeds 1..1000 --jobs 2 --logs none --out runs/moving
# The loader draws the cylinders, the goal's y and the wind from `seed` (forest.* keys,
# scenarios/README.md "Random forests"), with a clear corridor from start to goal guaranteed;
# scenario.resolved.yaml of each run holds the drawn forest (forest.enabled: false there).
# Noise: the paper's levels (Sec. III.B). Observer and thrust as in paper_wind_noise.yaml
# (decoupled observer gain, tilt compensation; see docs/model.md, "Observer" and "Tilt compensation").
name: moving_forest
seed: 1
duration: 30
noise:
  position_std: 0.05      # [m]
  other_std: 0.001        # [m/s, rad, rad/s]
observer:
  design: decoupled
controller:
  tilt_compensation: true
forest:
  enabled: true
  count: [6, 12]          # cylinders
  radius: [0.3, 0.6]      # [m]
  spacing: 0.5            # [m] between inflated cylinders
  corridor_width: 1.0     # [m]
  corridor_segments: 4
  corridor_lateral: 1.5   # [m]
  length: 10              # [m] start (0, 0), goal (10, y)
  width: 10               # [m] centres in |y| <= 5 (never too dense: 0 failures in 20000 seeds)
  goal_y: [-1.5, 1.5]     # [m]
  altitude: 1             # [m]
  endpoint_clearance: 1.0 # [m]
  wind: [0, 2]            # [m/s^2] horizontal, random direction
  speed: [0.0, 0.3]       # [m/s] each cylinder, random direction
