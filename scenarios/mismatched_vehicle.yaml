# Model error: the paper's forest under a constant wind, flown by a plant 20 % heavier and with
# 30 % more inertia than the vehicle the controller is designed for (vehicle.*, the defaults),
# whose rotors follow their commands with a 30 ms first-order lag. The offset-free design books
# the missing thrust as a vertical wind, (m_model - m_plant) g / m_model = -1.96 m/s^2 in steady
# hover, and the position settles on the goal with no offset (docs/model.md, "Plant").
name: mismatched_vehicle
wind:
  acceleration: [0.6, -0.5, 0.1]   # [m/s^2]
plant:
  vehicle:
    mass: 0.5616                   # [kg] 1.2 x vehicle.mass
    inertia: [6.3128e-3, 6.3128e-3, 11.4413e-3]   # [kg m^2] 1.3 x vehicle.inertia
  rotor_time_constant: 0.03        # [s]
obstacles:
  - {center: [2.5, 0.4], radius: 0.5}
  - {center: [3.6, -2.8], radius: 0.4}
  - {center: [5.0, 2.6], radius: 0.4}
  - {center: [6.3, -0.6], radius: 0.6}
  - {center: [8.4, 1.9], radius: 0.3}
  - {center: [9.0, -2.9], radius: 0.5}
