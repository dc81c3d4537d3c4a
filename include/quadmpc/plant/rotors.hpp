#pragma once
// The rotors as the plant has them (plant.rotor_time_constant, plant.rotor_force_std): the force
// each one applies while a command is held over a control period.
//   lag:    dF/dt = (F_cmd - F) / tau, so F(s) = F_cmd + (F(0) - F_cmd) exp(-s / tau) at time s
//           into the period (tau = 0: F(s) = F_cmd at once);
//   noise:  plus n ~ N(0, std^2) per rotor, drawn once per period and held over it;
//   bounds: the applied force stays within [0, F_max] (a rotor neither pulls nor exceeds its
//           maximum).
#include <cmath>

#include "quadmpc/common/random.hpp"
#include "quadmpc/common/types.hpp"

namespace quadmpc::plant {

class Rotors {
 public:
  /// `initial`: the lagged forces at t = 0 [N]; `max_force`: F_max [N]; `rng` draws the noise.
  Rotors(double time_constant, double force_std, double max_force, const InputVector& initial, Random rng);

  /// Holds `command` [N] from now for one period (and draws the period's noise).
  void begin_period(const InputVector& command);
  /// The force each rotor applies at time s [s] into the current period.
  InputVector force(double s) const {
    InputVector F = command_;
    if (time_constant_ > 0.0) F += (start_ - command_) * std::exp(-s / time_constant_);
    return (F + noise_).cwiseMax(0.0).cwiseMin(max_force_);
  }
  /// Ends the current period after dt [s]: the lagged forces become the next period's start.
  void end_period(double dt);

  /// Whether force(s) is the command itself (no lag, no noise): the plant is then the ideal one.
  bool ideal() const { return time_constant_ == 0.0 && force_std_ == 0.0; }
  const InputVector& noise() const { return noise_; }

 private:
  double time_constant_, force_std_, max_force_;
  InputVector start_, command_, noise_ = InputVector::Zero();
  Random rng_;
};

}  // namespace quadmpc::plant
