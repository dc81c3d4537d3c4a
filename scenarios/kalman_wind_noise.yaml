# The paper's forest under a constant wind and the paper's sensor noise (standard deviation
# 0.05 m on positions, 0.001 on the other measured states), estimated by the Kalman filter of the
# augmented model (observer.design: kalman; docs/model.md, "Observer") with its gain computed at
# every step from the first measurement on (gain: time_varying), V from noise.* and W from
# observer.kalman.*, and flown with the full model and its attitude compensation. This seed: hover
# position error RMS 5.3 mm and wind estimate error RMS 0.016 m/s^2 over the last 5 s. Over seeds
# 1..20 (scripts/kalman_hover.sh): median 5.5 mm and 0.015 m/s^2, against 18 mm and 0.17 m/s^2
# with `place` (-s 'observer.design=place observer.kalman.gain=steady_state') and 6.3 mm with the
# paper model; the position is limited by how many 0.05 m measurements the filter has averaged
# (the average of all of them misses by 4.9 mm, median over the same seeds).
name: kalman_wind_noise
seed: 7
wind:
  acceleration: [0.6, -0.5, 0.1]   # [m/s^2]
observer:
  design: kalman
  kalman:
    gain: time_varying
    position_std: 1.0e-4           # [m] per control period
    state_std: 1.0e-3              # per control period, SI unit of each other state
    wind_rate: 0.05                # [m/s^2/sqrt(s)]
controller:
  model: full
  attitude_compensation: true
  tilt_compensation: true
noise:
  position_std: 0.05               # [m]
  other_std: 0.001                 # [m/s, rad, rad/s]
obstacles:
  - {center: [2.5, 0.4], radius: 0.5}
  - {center: [3.6, -2.8], radius: 0.4}
  - {center: [5.0, 2.6], radius: 0.4}
  - {center: [6.3, -0.6], radius: 0.6}
  - {center: [8.4, 1.9], radius: 0.3}
  - {center: [9.0, -2.9], radius: 0.5}
