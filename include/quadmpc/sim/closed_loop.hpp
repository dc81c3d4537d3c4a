#pragma once
// The paper's whole system in closed loop (issue "The closed loop"): nonlinear plant with wind
// and sensor noise, Luenberger observer of state and wind, obstacle convexification with the
// seeded random tilt, offset-free target selector, two-stage MPC with fallbacks.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "quadmpc/mpc/controller.hpp"
#include "quadmpc/scenario/scenario.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "quadmpc/sim/flight_log.hpp"

namespace quadmpc::sim {

/// Optional observer of each step (progress, recording QPs for tests and benchmarks).
using StepCallback = std::function<void(const LogRow&, const mpc::Controller&)>;

/// Runs scenario s with its design. Never throws on a solver failure (handled by fallbacks).
RunResult run_closed_loop(const Scenario& s, const ControllerDesign& design,
                          const StepCallback& on_step = {});

}  // namespace quadmpc::sim
