#pragma once
// The paper's whole system in closed loop (issue "The closed loop"): nonlinear plant with wind
// and sensor noise, Luenberger observer of state and wind, obstacle convexification with the
// seeded random tilt, offset-free target selector, two-stage MPC with fallbacks.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <type_traits>
#include <vector>

#include "quadmpc/mpc/controller.hpp"
#include "quadmpc/scenario/scenario.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "quadmpc/sim/flight_log.hpp"

namespace quadmpc::sim {

/// Optional observer of each step (progress, recording QPs for tests and benchmarks).
template <int NX>
using BasicStepCallback = std::function<void(const LogRow&, const mpc::BasicController<NX>&)>;
using StepCallback = BasicStepCallback<kStates>;

/// Runs scenario s with its design (NX, from the design, is the scenario's controller.model).
/// Never throws on a solver failure (handled by fallbacks). The log's state columns are the
/// paper model's ten (the full model's psi and r estimates are not logged; the true psi is).
template <int NX>
RunResult run_closed_loop(const Scenario& s, const BasicControllerDesign<NX>& design,
                          const std::type_identity_t<BasicStepCallback<NX>>& on_step = {});

/// design_controller and run_closed_loop for the scenario's controller.model.
RunResult run_scenario(const Scenario& s, const KeyLocations& where = {});

}  // namespace quadmpc::sim
