#pragma once
// The controller as a component chosen by name (controller.type): from what the loop knows at a
// step (estimate, target, the planner's constraints) to the rotor force deviation to apply.
#include <memory>
#include <type_traits>
#include <string_view>

#include "quadmpc/common/types.hpp"
#include "quadmpc/mpc/controller_config.hpp"
#include "quadmpc/obstacles/free_region.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::mpc {

/// The constant data of a controller (from the scenario's design).
template <int NX>
struct BasicMpcModel {
  QUADMPC_MODEL_TYPES(NX);
  StateMatrix A;
  InputMatrix B;
  DisturbanceMatrix Bd;
  StateMatrix Q;            ///< stage weight (x - x_r)'Q(x - x_r)
  InputWeightMatrix R;      ///< stage weight (u - u_r)'R(u - u_r)
  StateMatrix P;            ///< DARE terminal weight (stage 2)
  GainMatrix K;             ///< LQR gain, u = u_r - K (x - x_r)
  StateVector x_lb, x_ub;   ///< state bounds (tilt) [rad], +-inf elsewhere
  InputVector u_lb, u_ub;   ///< input deviation bounds [N]
  double soft_penalty = 1e3;  ///< L1 weight of a halfplane violation [1/m]
  int stage1_horizon = 10;
  int stage2_horizon = 30;
  bool zero_yaw_torque = true;  ///< E u = 0 with E = yaw_torque_row()' (paper; the full model
                                ///< regulates the yaw and has no such row)
};
using MpcModel = BasicMpcModel<kStates>;

/// Yaw torque in units of kappa: kappa (F1 - F2 + F3 - F4) = kappa e'u, so e'u = 0 keeps yaw still.
inline InputVector yaw_torque_row() { return InputVector(1.0, -1.0, 1.0, -1.0); }

/// What the loop knows at this step.
template <int NX>
struct BasicControlInput {
  QUADMPC_MODEL_TYPES(NX);
  StateVector x_hat = StateVector::Zero();       ///< estimated model state
  DisturbanceVector d_hat = DisturbanceVector::Zero();  ///< estimated wind [m/s^2]
  StateVector x_r = StateVector::Zero();         ///< target state
  InputVector u_r = InputVector::Zero();         ///< target input deviation [N]
  obstacles::HorizonRegions regions;             ///< the halfplanes of each predicted stage
  bool stage2 = false;          ///< horizon N2 with terminal cost P and terminal set
  double terminal_level = 0.0;  ///< c of e'Pe <= c (stage 2; <= 0 disables the set)
};
using ControlInput = BasicControlInput<kStates>;

enum class InputSource {
  kOptimal,       ///< first input of a successful solve
  kShiftedPlan,   ///< fallback: the previous successful plan, shifted
  kLqr,           ///< the LQR law about the target (the MPC's last fallback, the lqr controller's law)
};
std::string_view to_string(InputSource source);

struct ControlOutput {
  InputVector u = InputVector::Zero();  ///< input deviation to apply [N], always finite
  InputSource source = InputSource::kOptimal;
  bool fallback = false;                ///< the input did not come from the controller's own law
  bool solved_qp = true;                ///< false: the controller solved no QP (result is empty)
  solvers::SolveResult result;          ///< of the (last) solve this step
  double solve_time_total_ms = 0.0;     ///< every solve this step (a terminal relaxation solves twice) [ms]
  bool terminal_relaxed = false;        ///< stage 2 solve retried without the terminal set
  int failed_solves = 0;                ///< solves this step that were not usable (bad status, or
                                        ///< a "solved" answer that was non-finite or misshapen)
  double max_soft_violation = 0.0;      ///< largest halfplane slack in the plan [m]
};

/// A controller. The QP accessors serve recording and tests; controllers that solve no QP
/// return null.
template <int NX>
class BasicController {
 public:
  virtual ~BasicController() = default;
  /// One control step.
  virtual ControlOutput step(const BasicControlInput<NX>& in) = 0;
  /// The QP solved at the last step, and the warm start given to that solve (null when cold).
  virtual const ocp::BasicOcpQp<NX>* last_qp() const { return nullptr; }
  virtual const ocp::BasicOcpSolution<NX>* last_qp_warm_start() const { return nullptr; }
};
using Controller = BasicController<kStates>;

/// u_r - K (x_hat - x_r), with the yaw torque projected out (when model.zero_yaw_torque) and
/// clipped to the input bounds.
template <int NX>
InputVector lqr_law(const BasicMpcModel<NX>& model, const BasicControlInput<NX>& in);

/// The LQR law about the selected target, no obstacle handling: the baseline that shows what the
/// MPC buys.
template <int NX>
class BasicLqrController final : public BasicController<NX> {
 public:
  explicit BasicLqrController(const BasicMpcModel<NX>& model) : model_(model) {}
  ControlOutput step(const BasicControlInput<NX>& in) override;

 private:
  BasicMpcModel<NX> model_;
};
using LqrController = BasicLqrController<kStates>;

struct NmpcSettings;

/// The controller controller.type names; `solver` is the QP backend of the controllers that
/// solve QPs (the lqr controller ignores it). The nmpc controller needs `nmpc` and the full
/// model (std::invalid_argument otherwise).
template <int NX>
std::unique_ptr<BasicController<NX>> make_controller(ControllerKind kind, const BasicMpcModel<NX>& model,
                                                     std::type_identity_t<std::unique_ptr<solvers::BasicQpSolver<NX>>> solver,
                                                     const solvers::SolverSettings& settings,
                                                     const NmpcSettings* nmpc = nullptr);

}  // namespace quadmpc::mpc
