#include "quadmpc/mpc/controller.hpp"

#include <stdexcept>

#include "quadmpc/mpc/mpc_controller.hpp"
#include "quadmpc/mpc/nmpc_controller.hpp"

namespace quadmpc::mpc {

std::string_view to_string(InputSource source) {
  switch (source) {
    case InputSource::kOptimal: return "optimal";
    case InputSource::kShiftedPlan: return "shifted_plan";
    case InputSource::kLqr: return "lqr";
  }
  return "unknown";
}

template <int NX>
InputVector lqr_law(const BasicMpcModel<NX>& model, const BasicControlInput<NX>& in) {
  InputVector u = in.u_r - model.K * (in.x_hat - in.x_r);
  if (!u.allFinite()) u = in.u_r.allFinite() ? in.u_r : InputVector::Zero();
  if (model.zero_yaw_torque) {
    const InputVector e = yaw_torque_row();
    u -= e * (e.dot(u) / e.squaredNorm());
  }
  return u.cwiseMax(model.u_lb).cwiseMin(model.u_ub);
}

template <int NX>
ControlOutput BasicLqrController<NX>::step(const BasicControlInput<NX>& in) {
  ControlOutput out;
  out.u = lqr_law(model_, in);
  out.source = InputSource::kLqr;
  out.solved_qp = false;
  return out;
}

template <int NX>
std::unique_ptr<BasicController<NX>> make_controller(ControllerKind kind, const BasicMpcModel<NX>& model,
                                                     std::type_identity_t<std::unique_ptr<solvers::BasicQpSolver<NX>>> solver,
                                                     const solvers::SolverSettings& settings,
                                                     const NmpcSettings* nmpc) {
  switch (kind) {
    case ControllerKind::kLqr: return std::make_unique<BasicLqrController<NX>>(model);
    case ControllerKind::kNmpc:
      if constexpr (NX == kFullStates) {
        if (nmpc) return std::make_unique<NmpcController>(model, *nmpc, std::move(solver), settings);
      }
      throw std::invalid_argument("make_controller: the nmpc controller needs the full model and its settings");
    case ControllerKind::kMpc: break;
  }
  return std::make_unique<BasicMpcController<NX>>(model, std::move(solver), settings);
}

#define QUADMPC_CONTROLLER_INSTANTIATE(NX)                                                          \
  template InputVector lqr_law(const BasicMpcModel<NX>&, const BasicControlInput<NX>&);            \
  template class BasicLqrController<NX>;                                                           \
  template std::unique_ptr<BasicController<NX>> make_controller(                                   \
      ControllerKind, const BasicMpcModel<NX>&, std::unique_ptr<solvers::BasicQpSolver<NX>>,       \
      const solvers::SolverSettings&, const NmpcSettings*);
QUADMPC_CONTROLLER_INSTANTIATE(kPaperStates)
QUADMPC_CONTROLLER_INSTANTIATE(kFullStates)
#undef QUADMPC_CONTROLLER_INSTANTIATE

}  // namespace quadmpc::mpc
