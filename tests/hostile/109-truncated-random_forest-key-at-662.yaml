# A random forest per seed, for Monte Carlo batches (scripts/monte_carlo.sh):
#   quadmpc sweep scenarios/random_forest.yaml --seeds 1..500 --jobs 2 --out runs/mc
# The loader draws the cylinders, the goal's y and the wind from `seed` (forest.* keys,
# scenarios/README.md "Random forests"), with a clear corridor from start to goal guaranteed;
# scenario.resolved.yaml of each run holds the drawn forest (forest.enabled: false there).
# Noise: the paper's levels (Sec. III.B). Observer and thrust as in paper_wind_noise.yaml
# (decoupled observer gain, tilt compensation; see docs/model.md, "Observer" and "Tilt compensation").
name: random_forest
seed: 1
durat