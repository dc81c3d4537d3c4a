#pragma once
// The vehicle.* keys: the physical parameters of the "+" quadrotor (plain data; the dynamics
// are in quadrotor.hpp).
#include <string_view>

#include "quadmpc/common/fields.hpp"
#include "quadmpc/common/types.hpp"

namespace quadmpc {

/// Physical parameters of the "+" quadrotor. Defaults: Luukkonen (2011), "Modelling and
/// control of quadcopter" (m, l, I); yaw_moment_coefficient = b/k = 1.140e-7/2.980e-6.
struct VehicleParams {
  double mass = 0.468;                      ///< [kg]
  double arm_length = 0.225;                ///< L [m], rotor to centre
  Vector3 inertia{4.856e-3, 4.856e-3, 8.801e-3};  ///< Ixx, Iyy, Izz [kg m^2]
  double yaw_moment_coefficient = 0.0383;   ///< kappa [m]: yaw torque = kappa (F1-F2+F3-F4)
  double radius = 0.3;                      ///< [m] horizontal radius that must clear obstacles

  /// The keys of the rigid body (mass, arm length, inertia, yaw moment coefficient), shared by
  /// vehicle.* and plant.vehicle.*; `default_note` adds to each documented default.
  template <class Archive, class Self>
  static void body_fields(Archive& a, Self& v, std::string_view default_note) {
    a.number("mass", v.mass,
             {.unit = "kg", .check = Check::positive(), .doc = "m (Luukkonen 2011)", .default_note = default_note});
    a.number("arm_length", v.arm_length,
             {.unit = "m", .check = Check::positive(), .doc = "L, rotor to centre", .default_note = default_note});
    a.numbers("inertia", std::array{&v.inertia[0], &v.inertia[1], &v.inertia[2]},
              {.unit = "kg m^2", .check = Check::positive(), .doc = "diagonal Ixx, Iyy, Izz",
               .default_note = default_note});
    a.number("yaw_moment_coefficient", v.yaw_moment_coefficient,
             {.unit = "m", .check = Check::non_negative(), .doc = "kappa: yaw torque = kappa (F1 - F2 + F3 - F4)",
              .default_note = default_note});
  }

  /// The vehicle.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& v) {
    body_fields(a, v, "");
    a.number("radius", v.radius,
             {.unit = "m", .check = Check::non_negative(), .doc = "horizontal radius that must clear the obstacles"});
  }
};

}  // namespace quadmpc
