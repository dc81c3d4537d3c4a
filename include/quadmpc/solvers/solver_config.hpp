#pragma once
// The solver keys of a scenario: which QP backend, and the test aid that corrupts solves.
#include "quadmpc/common/fields.hpp"

namespace quadmpc {

enum class SolverKind { kIpopt, kRiccati };

template <>
struct EnumNames<SolverKind> {
  static constexpr std::array<std::pair<std::string_view, SolverKind>, 2> kNames{
      {{"ipopt", SolverKind::kIpopt}, {"riccati", SolverKind::kRiccati}}};
};

/// Test aid: make a fraction of the QP solves fail or return garbage (controller.fault_injection).
enum class FaultMode {
  kFail,       ///< status numerical_error, no solution
  kNan,        ///< status solved, but the first input is NaN
  kWrongSize,  ///< status solved, but the plan is one step short
  kMixed,      ///< one of the three above, drawn per fault
};

template <>
struct EnumNames<FaultMode> {
  static constexpr std::array<std::pair<std::string_view, FaultMode>, 4> kNames{
      {{"fail", FaultMode::kFail}, {"nan", FaultMode::kNan}, {"wrong_size", FaultMode::kWrongSize},
       {"mixed", FaultMode::kMixed}}};
};

struct FaultInjectionConfig {
  double fraction = 0.0;  ///< share of solves to corrupt, in [0, 1]
  FaultMode mode = FaultMode::kMixed;

  /// The controller.fault_injection.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& f) {
    a.number("fraction", f.fraction,
             {.check = Check::interval(0.0, 1.0, false),
              .doc = "test aid: share of QP solves made to fail or return garbage (deterministic from `seed`)"});
    a.choice("mode", f.mode,
             {.doc = "what an injected fault does: a failed status, a NaN first input under a `solved` status, "
                     "a plan one step short, or one of these at random"});
  }
};

}  // namespace quadmpc
