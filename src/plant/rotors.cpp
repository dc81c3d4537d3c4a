#include "quadmpc/plant/rotors.hpp"

namespace quadmpc::plant {

Rotors::Rotors(double time_constant, double force_std, double max_force, const InputVector& initial, Random rng)
    : time_constant_(time_constant), force_std_(force_std), max_force_(max_force), start_(initial),
      command_(initial), rng_(std::move(rng)) {}

void Rotors::begin_period(const InputVector& command) {
  command_ = command;
  if (force_std_ > 0.0)
    for (int i = 0; i < kInputs; ++i) noise_(i) = force_std_ * rng_.normal();
}

void Rotors::end_period(double dt) {
  if (time_constant_ > 0.0) start_ = command_ + (start_ - command_) * std::exp(-dt / time_constant_);
  else start_ = command_;
}

}  // namespace quadmpc::plant
