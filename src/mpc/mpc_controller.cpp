#include "quadmpc/mpc/mpc_controller.hpp"

#include <algorithm>
#include <cmath>

#include "quadmpc/obstacles/cylinder.hpp"

// Each obstacle a scenario may hold becomes one general row of every stage.
static_assert(quadmpc::ocp::kMaxGeneral >= static_cast<int>(quadmpc::obstacles::kMaxObstacles));

namespace quadmpc::mpc {

template <int NX>
BasicMpcController<NX>::BasicMpcController(const MpcModel& model, SolverKind solver,
                             const solvers::SolverSettings& settings)
    : BasicMpcController(model, solvers::make_solver<NX>(solver, settings), settings) {}

template <int NX>
BasicMpcController<NX>::BasicMpcController(const MpcModel& model, std::unique_ptr<QpSolver> solver,
                             const solvers::SolverSettings& settings)
    : model_(model), solver_(std::move(solver)), settings_(settings) {
  const int n = std::max(model.stage1_horizon, model.stage2_horizon);
  qp_.resize(n);
  qp_.resize(model.stage1_horizon);
  solver_->reserve(n);
}

template <int NX>
void BasicMpcController<NX>::build(const ControlInput& in, OcpQp& qp) const {
  const int N = in.stage2 ? model_.stage2_horizon : model_.stage1_horizon;
  qp.resize(N);
  qp.x0 = in.x_hat;
  const StateVector b = model_.Bd * in.d_hat;
  // Stage cost (x - x_r)'Q(x - x_r) + (u - u_r)'R(u - u_r) in the QP's 1/2 z'Hz + h'z form.
  for (int k = 0; k <= N; ++k) {
    typename OcpQp::Stage& st = qp.stages[static_cast<std::size_t>(k)];
    st.A = model_.A;
    st.B = model_.B;
    st.b = b;
    const StateMatrix& W = (k == N && in.stage2) ? model_.P : model_.Q;
    st.Q = 2.0 * W;
    st.q = -2.0 * W * in.x_r;
    st.R = 2.0 * model_.R;
    st.r = -2.0 * model_.R * in.u_r;
    st.x_lb = model_.x_lb;
    st.x_ub = model_.x_ub;
    st.u_lb = model_.u_lb;
    st.u_ub = model_.u_ub;
    // Halfplanes n'p >= offset on predicted positions k >= 1 (x_0 is given), soft:
    // -n_x x - n_y y - s <= -offset.
    const obstacles::FreeRegion* region = in.regions.at(k);
    const int rows = region ? region->size() : 0;
    st.resize_general(rows);
    for (int i = 0; i < rows; ++i) {
      const auto& h = (*region)[i];
      st.G(i, state_index::kX) = -h.normal.x();
      st.G(i, state_index::kY) = -h.normal.y();
      st.g(i) = -h.offset;
      st.soft(i) = model_.soft_penalty;
    }
    if (model_.zero_yaw_torque && k < N) {
      st.resize_equality(1);
      st.E.row(0) = yaw_torque_row().transpose();
    } else {
      st.resize_equality(0);
    }
  }
  qp.terminal.active = in.stage2 && in.terminal_level > 0.0;
  qp.terminal.P = model_.P;
  qp.terminal.center = in.x_r;
  qp.terminal.level = in.terminal_level;
}

template <int NX>
bool BasicMpcController<NX>::usable(const OcpQp& qp, const OcpSolution& sol,
                           const solvers::SolveResult& r) const {
  if (!r.ok()) return false;  // an invalid problem (r.error) or an unsolved one
  if (static_cast<int>(sol.u.size()) != qp.horizon || static_cast<int>(sol.x.size()) != qp.horizon + 1)
    return false;
  for (const auto& u : sol.u)
    if (!u.allFinite()) return false;  // the whole plan: it may be replayed as a fallback
  for (const auto& x : sol.x)
    if (!x.allFinite()) return false;
  const InputVector& u0 = sol.u[0];
  constexpr double kBoundTolerance = 1e-6;  // [N]
  return ((u0 - model_.u_ub).array() <= kBoundTolerance).all() &&
         ((model_.u_lb - u0).array() <= kBoundTolerance).all();
}

template <int NX>
void BasicMpcController<NX>::shift_into_warm_start(const OcpQp& qp) {
  // Shifted previous solution, only when its horizon matches the new problem.
  have_warm_ = plan_age_ == 0 && static_cast<int>(plan_.u.size()) == qp.horizon;
  if (!have_warm_) return;
  warm_ = plan_;
  const int N = qp.horizon;
  for (int k = 0; k < N; ++k) {
    const std::size_t j = static_cast<std::size_t>(std::min(k + 1, N - 1));
    warm_.u[static_cast<std::size_t>(k)] = plan_.u[j];
    warm_.pi[static_cast<std::size_t>(k)] = plan_.pi[j];
    warm_.mu_u_lb[static_cast<std::size_t>(k)] = plan_.mu_u_lb[j];
    warm_.mu_u_ub[static_cast<std::size_t>(k)] = plan_.mu_u_ub[j];
    warm_.nu[static_cast<std::size_t>(k)] = plan_.nu[j];
  }
  for (int k = 0; k <= N; ++k) {
    const std::size_t j = static_cast<std::size_t>(std::min(k + 1, N));
    const std::size_t kk = static_cast<std::size_t>(k);
    warm_.x[kk] = plan_.x[j];
    warm_.mu_x_lb[kk] = plan_.mu_x_lb[j];
    warm_.mu_x_ub[kk] = plan_.mu_x_ub[j];
    const int ng = qp.stages[kk].num_general();
    if (plan_.s[j].size() == ng) {
      warm_.s[kk] = plan_.s[j];
      warm_.mu_g[kk] = plan_.mu_g[j];
      warm_.mu_s[kk] = plan_.mu_s[j];
    } else {
      warm_.s[kk].setZero(ng);
      warm_.mu_g[kk].setZero(ng);
      warm_.mu_s[kk].setZero(ng);
    }
  }
  warm_.x[0] = qp.x0;
}

template <int NX>
bool BasicMpcController<NX>::solve_once(const OcpSolution* start, ControlOutput& out) {
  out.result = solve_problem(qp_, start, solution_);
  out.solve_time_total_ms += out.result.solve_time_ms;
  bool ok = usable(qp_, solution_, out.result);
  if (!ok) ++out.failed_solves;
  if (!ok && qp_.terminal.active) {
    // The terminal set can be out of reach from far away: keep the terminal cost, drop the set.
    qp_.terminal.active = false;
    out.terminal_relaxed = true;
    out.result = solve_problem(qp_, nullptr, solution_);
    out.solve_time_total_ms += out.result.solve_time_ms;
    ok = usable(qp_, solution_, out.result);
    if (!ok) ++out.failed_solves;
  }
  return ok;
}

template <int NX>
ControlOutput BasicMpcController<NX>::step(const ControlInput& in) {
  ControlOutput out;
  build(in, qp_);
  shift_into_warm_start(qp_);
  linearize(in, have_warm_ ? &warm_ : nullptr, qp_);
  bool ok = solve_once(have_warm_ ? &warm_ : nullptr, out);
  // Further SQP iterations (nonlinear MPC): relinearise about the last solution and solve again
  // from it. A later QP that fails leaves the last usable solution (and its result) in place.
  for (int it = 1; ok && it < iterations(); ++it) {
    warm_ = solution_;
    have_warm_ = true;
    const solvers::SolveResult kept = out.result;
    linearize(in, &warm_, qp_);
    if (!solve_once(&warm_, out)) {
      solution_ = warm_;
      out.result = kept;
      break;
    }
  }
  if (ok) {
    out.u = solution_.u[0];
    out.source = InputSource::kOptimal;
    for (const auto& s : solution_.s)
      if (s.size() > 0) out.max_soft_violation = std::max(out.max_soft_violation, s.maxCoeff());
    plan_ = solution_;
    plan_age_ = 0;
    return out;
  }
  // Fallbacks: the previous plan, shifted by the steps since it was made, else LQR.
  out.fallback = true;
  if (plan_age_ >= 0 && plan_age_ + 1 < static_cast<int>(plan_.u.size())) {
    ++plan_age_;
    out.u = plan_.u[static_cast<std::size_t>(plan_age_)];
    out.source = InputSource::kShiftedPlan;
    if (out.u.allFinite()) return out;
  }
  plan_age_ = -1;
  out.u = lqr_law(model_, in);
  out.source = InputSource::kLqr;
  return out;
}

template class BasicMpcController<kPaperStates>;
template class BasicMpcController<kFullStates>;

}  // namespace quadmpc::mpc
