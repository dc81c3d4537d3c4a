#pragma once
// The solver part of the configuration (controller.solver, controller.fault_injection), owned by
// the solvers component: the scenario includes it, the solvers need nothing of the scenario.

namespace quadmpc {

enum class SolverKind { kIpopt, kRiccati };

/// Test aid: make a fraction of the QP solves fail or return garbage (controller.fault_injection).
enum class FaultMode {
  kFail,       ///< status numerical_error, no solution
  kNan,        ///< status solved, but the first input is NaN
  kWrongSize,  ///< status solved, but the plan is one step short
  kMixed,      ///< one of the three above, drawn per fault
};
struct FaultInjectionConfig {
  double fraction = 0.0;  ///< share of solves to corrupt, in [0, 1]
  FaultMode mode = FaultMode::kMixed;
};

}  // namespace quadmpc
