#pragma once
// QPs recorded from a real closed-loop run (issue "Speed": the shared QP library's recorded
// half, and the benchmark's workload). Each is the problem exactly as the controller posed it
// at that step, with the warm start it was given.
#include <optional>
#include <vector>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/scenario/scenario.hpp"
#include "quadmpc/sim/controller_design.hpp"

namespace quadmpc::sim {

/// One QP of the model with NX states.
template <int NX>
struct BasicRecordedQp {
  int step = 0;                              ///< control step k (t = k dt)
  int stage = 1;                             ///< MPC stage (1 or 2)
  bool stage_switch = false;                 ///< the first stage-2 step
  bool terminal_relaxed = false;             ///< the terminal set was dropped: qp is the re-solve, cold
  ocp::BasicOcpQp<NX> qp;
  std::optional<ocp::BasicOcpSolution<NX>> warm_start;  ///< what the loop passed to the solver
};
using RecordedQp = BasicRecordedQp<kStates>;

/// Runs s in closed loop with design (of s's controller.model) and keeps `count` of its QPs,
/// evenly spread over the run's steps (first and last included; all of them when the run has
/// fewer steps). count >= 1.
template <int NX>
std::vector<BasicRecordedQp<NX>> record_qps(const Scenario& s, const BasicControllerDesign<NX>& design, int count);

}  // namespace quadmpc::sim
