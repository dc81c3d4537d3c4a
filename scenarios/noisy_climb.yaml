# A diagonal climb from (0, 0, 0.5) to (7, 7, 2) past three cylinders under the paper's sensor
# noise (0.05 m on positions, 0.001 on the other measured states), with the paper's observer.
# The noise moves x_0 and the target from step to step, so in stage 2 the terminal set is
# near-active at every step: the workload of the solver's noisy stage 2 (docs/speed.md,
# "The tail"). `quadmpc bench scenarios/noisy_climb.yaml --cold` times it.
name: noisy_climb
duration: 30
start:
  position: [0.0, 0.0, 0.5]        # [m]
goal:
  position: [7.0, 7.0, 2.0]        # [m]
noise:
  position_std: 0.05               # [m]
  other_std: 0.001                 # [m/s, rad, rad/s]
obstacles:
  - {center: [2.0, 2.3], radius: 0.5}
  - {center: [3.8, 3.4], radius: 0.5}
  - {center: [5.3, 5.6], radius: 0.4}
