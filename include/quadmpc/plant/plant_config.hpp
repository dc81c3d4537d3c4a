#pragma once
// The plant.* keys: what the simulated vehicle flies with, which may differ from the vehicle the
// controller is designed for (vehicle.*), and how its rotors respond (plain data; the dynamics
// are in quadrotor.hpp, the rotors in rotors.hpp).
#include "quadmpc/common/fields.hpp"
#include "quadmpc/plant/vehicle.hpp"

namespace quadmpc {

struct PlantConfig {
  int substeps = 10;  ///< RK4 substeps per control period
  /// The rigid body the plant flies with (mass, arm length, inertia, yaw moment coefficient; the
  /// radius is unused). The scenario loader copies each of these keys that the scenario does not
  /// set from vehicle.*, so by default the plant is the model.
  VehicleParams vehicle;
  double rotor_time_constant = 0.0;  ///< [s] first-order lag of each rotor force, 0 = none
  double rotor_force_std = 0.0;      ///< [N] seeded noise on each applied rotor force, per period

  /// The plant.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& p) {
    a.integer("substeps", p.substeps, {.check = Check::range(1, 1000), .doc = "RK4 substeps per control period"});
    a.group("vehicle", "the rigid body the plant flies with, when it differs from vehicle.* (the model)",
            [&](auto& g) { VehicleParams::body_fields(g, p.vehicle, "(vehicle.* when not set)"); });
    a.number("rotor_time_constant", p.rotor_time_constant,
             {.unit = "s", .check = Check::non_negative(),
              .doc = "first-order lag of each rotor force towards its command, dF/dt = (F_cmd - F) / tau (0: none)"});
    a.number("rotor_force_std", p.rotor_force_std,
             {.unit = "N", .check = Check::non_negative(),
              .doc = "std of the seeded Gaussian noise added to each applied rotor force, held over each control "
                     "period"});
  }
};

}  // namespace quadmpc
