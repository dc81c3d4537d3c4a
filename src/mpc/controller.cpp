#include "quadmpc/mpc/controller.hpp"

#include "quadmpc/mpc/mpc_controller.hpp"

namespace quadmpc::mpc {

std::string_view to_string(InputSource source) {
  switch (source) {
    case InputSource::kOptimal: return "optimal";
    case InputSource::kShiftedPlan: return "shifted_plan";
    case InputSource::kLqr: return "lqr";
  }
  return "unknown";
}

InputVector lqr_law(const MpcModel& model, const ControlInput& in) {
  InputVector u = in.u_r - model.K * (in.x_hat - in.x_r);
  if (!u.allFinite()) u = in.u_r.allFinite() ? in.u_r : InputVector::Zero();
  if (model.zero_yaw_torque) {
    const InputVector e = yaw_torque_row();
    u -= e * (e.dot(u) / e.squaredNorm());
  }
  return u.cwiseMax(model.u_lb).cwiseMin(model.u_ub);
}

ControlOutput LqrController::step(const ControlInput& in) {
  ControlOutput out;
  out.u = lqr_law(model_, in);
  out.source = InputSource::kLqr;
  out.solved_qp = false;
  return out;
}

std::unique_ptr<Controller> make_controller(ControllerKind kind, const MpcModel& model,
                                            std::unique_ptr<solvers::QpSolver> solver,
                                            const solvers::SolverSettings& settings) {
  switch (kind) {
    case ControllerKind::kLqr: return std::make_unique<LqrController>(model);
    case ControllerKind::kMpc: break;
  }
  return std::make_unique<MpcController>(model, std::move(solver), settings);
}

}  // namespace quadmpc::mpc
