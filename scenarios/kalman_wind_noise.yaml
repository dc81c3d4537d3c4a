# The paper's forest under a constant wind and the paper's sensor noise (standard deviation
# 0.05 m on positions, 0.001 on the other measured states), estimated by the Kalman filter of the
# augmented model (observer.design: kalman; docs/model.md, "Observer") with its gain computed at
# every step from the first measurement on (gain: time_varying), V from noise.* and W from
# observer.kalman.*. Over the last 5 s of hover (seeds 1..10): wind estimate error RMS about
# 0.015 m/s^2 and hover position error RMS about 6.5 mm (median), against 0.14 m/s^2 and 78 mm
# with `place`; the position is then limited by how many 0.05 m measurements the filter has averaged.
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
