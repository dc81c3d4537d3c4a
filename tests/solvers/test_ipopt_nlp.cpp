// The nonlinear MPC's NLP by Ipopt (solvers/nlp_solver.hpp): hover is its fixed point, its
// answer satisfies the nonlinear dynamics and is a KKT point of the linearised QP, it agrees
// with a Gauss-Newton SQP iterated to convergence through the riccati QP backend, warm starts
// pay, bad input is an error and not an exception. The second derivatives it uses are checked
// against differences of the exact first ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "quadmpc/design/riccati.hpp"
#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/model/nonlinear_model.hpp"
#include "quadmpc/solvers/ipopt_solver.hpp"
#include "quadmpc/solvers/nlp_solver.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/ipopt_nlp_tnlp.hpp"

namespace quadmpc::solvers {
namespace {

constexpr int NX = kFullStates;
using State = StateVectorN<NX>;
using StateMat = StateMatrixN<NX>;
using Qp = ocp::BasicOcpQp<NX>;
using Sol = ocp::BasicOcpSolution<NX>;

plant::QuadrotorParams params() { return plant::QuadrotorParams::from(VehicleParams{}, 9.81); }

const model::NonlinearModel& dynamics() {
  static const model::NonlinearModel m(params(), 0.1, 2);
  return m;
}

/// The full model's MPC weights (as tests/mpc/test_nmpc_controller.cpp): Q = I, R = 0.02 I,
/// the DARE's P and K of the ZOH model at hover, yaw 0.
struct Weights {
  StateMat Q = StateMat::Identity();
  InputWeightMatrix R = 0.02 * InputWeightMatrix::Identity();
  StateMat P;
  GainMatrixN<NX> K;
};
const Weights& weights() {
  static const Weights w = [] {
    Weights r;
    const auto m = model::discretize(model::linearize_full_at_hover(params(), 0.0), 0.1, Discretization::kZoh);
    const auto dare = design::solve_dare<NX>(m.A, m.B, r.Q, r.R);
    EXPECT_TRUE(dare.ok);
    r.P = dare.P;
    r.K = dare.K;
    return r;
  }();
  return w;
}

struct Problem {
  Qp qp;
  DisturbanceVector d = DisturbanceVector::Zero();
  State x_r = State::Zero();
  InputVector u_r = InputVector::Zero();
};

/// The MPC's problem as BasicMpcController::build() writes it: (x - x_r)'Q(x - x_r) +
/// (u - u_r)'R(u - u_r) per stage, P at the end, tilt |phi|, |theta| <= 0.9, |u_i| <= m g / 4,
/// no general rows, no terminal set (the dynamics rows are left at their defaults: the NLP
/// does not read them).
Problem make_problem(const State& x0, const State& x_r, const InputVector& u_r, const DisturbanceVector& d, int N) {
  const Weights& w = weights();
  Problem p;
  p.d = d;
  p.x_r = x_r;
  p.u_r = u_r;
  p.qp.resize(N);
  p.qp.x0 = x0;
  for (int k = 0; k <= N; ++k) {
    ocp::BasicStage<NX>& st = p.qp.stages[k];
    const StateMat& W = k == N ? w.P : w.Q;
    st.Q = 2.0 * W;
    st.q = -2.0 * W * x_r;
    st.R = 2.0 * w.R;
    st.r = -2.0 * w.R * u_r;
    st.x_lb = State::Constant(-ocp::kInf);
    st.x_ub = State::Constant(ocp::kInf);
    st.x_lb(state_index::kPhi) = st.x_lb(state_index::kTheta) = -0.9;
    st.x_ub(state_index::kPhi) = st.x_ub(state_index::kTheta) = 0.9;
    st.u_lb = InputVector::Constant(-params().hover_force());
    st.u_ub = InputVector::Constant(params().hover_force());
    st.resize_general(0);
    st.resize_equality(0);
  }
  p.qp.terminal.active = false;
  p.qp.terminal.P = w.P;
  p.qp.terminal.center = x_r;
  p.qp.terminal.level = 0.0;
  return p;
}

/// A soft halfplane n'(x, y) >= offset on the positions of stages first..N (one general row):
/// -n_x x - n_y y - s <= -offset, L1 weight 1e3 (the MPC's obstacle rows).
void add_halfplane(Qp& qp, double nx, double ny, double offset, int first) {
  for (int k = first; k <= qp.horizon; ++k) {
    ocp::BasicStage<NX>& st = qp.stages[k];
    st.resize_general(1);
    st.G(0, state_index::kX) = -nx;
    st.G(0, state_index::kY) = -ny;
    st.g(0) = -offset;
    st.soft(0) = 1e3;
  }
}

/// About half of (x_N - x_r)'P(x_N - x_r) at the answer without the set (measured: 0.25): the set
/// is feasible and binds.
constexpr double kFarTerminalLevel = 0.12;

/// Test 2's problem: a tilted, spinning start against a strong wind, a tilted target (the trim
/// that holds the wind), a halfplane y >= -0.325 on every predicted stage (the start moves
/// towards it at 0.6 m/s: it is violated at k = 1, softly, and binds at k = 2) and the terminal
/// set active and binding. (At y >= -0.32 instead, one rotor bound at k = 2 is active with a
/// multiplier of 9e-4: nearly degenerate, so Ipopt's answer at tol 1e-8 is off by 7e-5 N there,
/// 2e-7 at tol 1e-10. Here every active bound has a multiplier >= 7.)
Problem far_problem() {
  State x0;
  x0 << 0.5, -0.3, 1.2, 0.8, -0.6, 0.2, 0.35, -0.3, 0.5, -0.4, 0.2, 0.3;
  const DisturbanceVector d(0.0, 6.0, 0.0);
  const model::HoverTrim trim = model::hover_trim(params(), 0.0, d);
  State x_r = State::Zero();
  x_r.head<3>() = Vector3(2.0, 1.0, 1.5);
  x_r(state_index::kPhi) = trim.phi;
  x_r(state_index::kTheta) = trim.theta;
  Problem p = make_problem(x0, x_r, trim.u, d, 30);
  add_halfplane(p.qp, 0.0, 1.0, -0.325, 1);
  p.qp.terminal.active = true;
  p.qp.terminal.level = kFarTerminalLevel;
  return p;
}

/// A wind-free climb: from rest at (0, 0, 1) to (1.5, 0.4, 2.5), the halfplane x <= 1.1
/// between the two (binding at the end, no terminal set).
Problem climb_problem() {
  State x0 = State::Zero();
  x0.head<3>() = Vector3(0.0, 0.0, 1.0);
  State x_r = State::Zero();
  x_r.head<3>() = Vector3(1.5, 0.4, 2.5);
  Problem p = make_problem(x0, x_r, InputVector::Zero(), DisturbanceVector::Zero(), 30);
  add_halfplane(p.qp, -1.0, 0.0, -1.1, 1);
  return p;
}

/// max_k |x_{k+1} - phi(x_k, u_k, d)|.
double defect(const Sol& s, const DisturbanceVector& d) {
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < s.x.size(); ++k)
    worst = std::max(worst, (s.x[k + 1] - dynamics().step(s.x[k], s.u[k], d)).cwiseAbs().maxCoeff());
  return worst;
}

double max_diff_x(const Sol& a, const Sol& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) worst = std::max(worst, (a.x[k] - b.x[k]).cwiseAbs().maxCoeff());
  return worst;
}
double max_diff_u(const Sol& a, const Sol& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.u.size(); ++k) worst = std::max(worst, (a.u[k] - b.u[k]).cwiseAbs().maxCoeff());
  return worst;
}

/// Sets the dynamics rows of qp to phi linearised about (x, u) of `at`.
void linearize_about(Qp& qp, const Sol& at, const DisturbanceVector& d) {
  for (int k = 0; k < qp.horizon; ++k) {
    ocp::BasicStage<NX>& st = qp.stages[k];
    const State next = dynamics().linearize(at.x[k], at.u[k], d, st.A, st.B);
    st.b = next - st.A * at.x[k] - st.B * at.u[k];
  }
}

/// The Gauss-Newton SQP (the nonlinear MPC's iteration) with full steps until the step is below
/// 1e-10: each QP has phi linearised about the current iterate and is solved by the riccati
/// backend. Starts from the rollout of phi under the LQR law about the target (clipped to the
/// input bounds), which has nothing to do with Ipopt's start.
struct SqpOutcome {
  Sol sol;
  int iterations = 0;
  double last_step = std::numeric_limits<double>::infinity();
  bool qps_ok = true;
};
SqpOutcome gauss_newton_sqp(const Problem& p, int max_iterations) {
  SolverSettings settings;
  settings.tolerance = 1e-12;
  settings.max_iterations = 200;
  const auto qp_solver = make_solver<NX>(SolverKind::kRiccati, settings);
  Qp qp = p.qp;
  const int N = qp.horizon;
  SqpOutcome out;
  Sol& it = out.sol;
  it.resize_like(qp);
  it.x[0] = qp.x0;
  for (int k = 0; k < N; ++k) {
    const InputVector u = p.u_r - weights().K * (it.x[k] - p.x_r);
    it.u[k] = u.cwiseMax(qp.stages[k].u_lb).cwiseMin(qp.stages[k].u_ub);
    it.x[k + 1] = dynamics().step(it.x[k], it.u[k], p.d);
  }
  Sol next;
  for (out.iterations = 1; out.iterations <= max_iterations; ++out.iterations) {
    linearize_about(qp, it, p.d);
    const SolveResult r = qp_solver->solve(qp, nullptr, next);
    if (!r.ok()) {
      out.qps_ok = false;
      ADD_FAILURE() << "SQP iteration " << out.iterations << ": " << to_string(r.status) << " " << r.detail;
      return out;
    }
    out.last_step = std::max(max_diff_x(next, it), max_diff_u(next, it));
    it = next;
    if (out.last_step < 1e-10) break;
  }
  return out;
}

SolverSettings nlp_settings() {
  SolverSettings s;
  s.max_iterations = 200;
  return s;
}

TEST(IpoptNlp, Name) { EXPECT_EQ(make_ipopt_nlp_solver(SolverSettings{})->name(), "ipopt"); }

TEST(IpoptNlp, SecondDerivativesAreThoseOfTheExactJacobian) {
  // Central differences of linearize's exact Jacobian in each curved variable z_j give
  // sum_i w_i d^2 phi_i / dz dz_j to O(h^2); the other directions (positions, velocities)
  // change no Jacobian entry at all.
  State s;
  s << 0.5, -0.3, 1.2, 0.8, -0.6, 0.2, 0.35, -0.3, 0.5, -0.4, 0.2, 0.3;
  const InputVector u(0.3, -0.2, 0.5, 0.1);
  const DisturbanceVector d(0.5, 6.0, -1.0);
  State w;
  w << 1.0, -2.0, 0.5, 3.0, -1.0, 2.0, 0.7, -0.4, 1.5, -2.5, 0.9, 1.1;
  internal::CurvedHessian H;
  const State phi = internal::weighted_dynamics_hessian(dynamics(), s, u, d, w, H);
  EXPECT_LT((phi - dynamics().step(s, u, d)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  // gradient of w'phi in (s, u) from the exact Jacobians
  const auto gradient = [&](const State& ss, const InputVector& uu) {
    StateMat A;
    InputMatrixN<NX> B;
    dynamics().linearize(ss, uu, d, A, B);
    Eigen::Matrix<double, NX + kInputs, 1> g;
    g << A.transpose() * w, B.transpose() * w;
    return g;
  };
  const double h = 1e-5;
  double worst = 0.0, scale = 0.0;
  for (int j = 0; j < NX + kInputs; ++j) {
    State sp = s, sm = s;
    InputVector up = u, um = u;
    if (j < NX) {
      sp(j) += h;
      sm(j) -= h;
    } else {
      up(j - NX) += h;
      um(j - NX) -= h;
    }
    const Eigen::Matrix<double, NX + kInputs, 1> col = (gradient(sp, up) - gradient(sm, um)) / (2.0 * h);
    if (j < internal::kCurvedStateBegin) {
      EXPECT_LT(col.cwiseAbs().maxCoeff(), 1e-9) << "phi is affine in state " << j;
      continue;
    }
    const int c = j - internal::kCurvedStateBegin;  // curved index of direction j
    // Rows of col: states 0..5 (must vanish), curved states, inputs.
    EXPECT_LT(col.head<internal::kCurvedStateBegin>().cwiseAbs().maxCoeff(), 1e-9) << j;
    const Eigen::Matrix<double, internal::kCurvedVariables, 1> fd = col.tail<internal::kCurvedVariables>();
    worst = std::max(worst, (fd - H.col(c)).cwiseAbs().maxCoeff());
    scale = std::max(scale, H.col(c).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 1e-2);  // not trivially zero
  EXPECT_LT(worst, 1e-6 * (1.0 + scale)) << "scale " << scale;
}

TEST(IpoptNlp, TnlpDerivativesMatchFiniteDifferences) {
  // The TNLP's callbacks on test 2's problem (dynamics, soft rows, terminal row) at a point off
  // the solution: the Jacobian is the central difference of eval_g, the Hessian (lower triangle,
  // no duplicates) that of obj_factor grad f + J' lambda.
  using Ipopt::Index;
  const Problem p = far_problem();
  Sol sol;
  ASSERT_TRUE(make_ipopt_nlp_solver(nlp_settings())->solve(p.qp, dynamics(), p.d, nullptr, sol).ok());
  Sol out;
  out.resize_like(p.qp);
  Ipopt::SmartPtr<internal::NlpTnlp> tnlp = new internal::NlpTnlp;
  tnlp->set_problem(p.qp, dynamics(), p.d, &sol, true, out);
  EXPECT_TRUE(tnlp->has_primal_start());
  EXPECT_TRUE(tnlp->has_multiplier_start());
  Index n = 0, m = 0, nnz_jac = 0, nnz_h = 0;
  Ipopt::TNLP::IndexStyleEnum style;
  ASSERT_TRUE(tnlp->get_nlp_info(n, m, nnz_jac, nnz_h, style));
  EXPECT_EQ(n, 31 * 12 + 30 * 4 + 30);       // x, u, one slack per soft row
  EXPECT_EQ(m, 12 + 30 * 12 + 30 + 1);       // x_0, dynamics, halfplanes, terminal row
  Eigen::VectorXd x(n), z_l(n), z_u(n), lambda(m);
  ASSERT_TRUE(tnlp->get_starting_point(n, true, x.data(), true, z_l.data(), z_u.data(), m, true, lambda.data()));
  EXPECT_EQ(x.segment<12>(16), sol.x[1]);  // the start's primal part: [x_0, u_0, x_1, ...]
  EXPECT_EQ(lambda.segment<12>(12), sol.pi[0]);
  Eigen::VectorXd noise = Eigen::VectorXd::LinSpaced(n, 0.0, 37.0).array().sin() * 0.05;
  x += noise;
  lambda += Eigen::VectorXd::LinSpaced(m, 0.0, 11.0).array().cos().matrix();
  const double obj_factor = 0.7;

  std::vector<Index> jr(nnz_jac), jc(nnz_jac), hr(nnz_h), hc(nnz_h);
  std::vector<double> jv(nnz_jac), hv(nnz_h);
  ASSERT_TRUE(tnlp->eval_jac_g(n, x.data(), true, m, nnz_jac, jr.data(), jc.data(), nullptr));
  ASSERT_TRUE(tnlp->eval_jac_g(n, x.data(), true, m, nnz_jac, nullptr, nullptr, jv.data()));
  ASSERT_TRUE(tnlp->eval_h(n, x.data(), true, obj_factor, m, lambda.data(), true, nnz_h, hr.data(), hc.data(), nullptr));
  ASSERT_TRUE(tnlp->eval_h(n, x.data(), true, obj_factor, m, lambda.data(), true, nnz_h, nullptr, nullptr, hv.data()));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n), H = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXi seen_j = Eigen::MatrixXi::Zero(m, n), seen_h = Eigen::MatrixXi::Zero(n, n);
  for (Index e = 0; e < nnz_jac; ++e) {
    J(jr[e], jc[e]) = jv[e];
    ++seen_j(jr[e], jc[e]);
  }
  for (Index e = 0; e < nnz_h; ++e) {
    ASSERT_GE(hr[e], hc[e]) << "not in the lower triangle";
    H(hr[e], hc[e]) = H(hc[e], hr[e]) = hv[e];
    ++seen_h(hr[e], hc[e]);
  }
  EXPECT_LE(seen_j.maxCoeff(), 1) << "duplicate Jacobian entries";
  EXPECT_LE(seen_h.maxCoeff(), 1) << "duplicate Hessian entries";

  const auto constraints = [&](const Eigen::VectorXd& xx) {
    Eigen::VectorXd g(m);
    EXPECT_TRUE(tnlp->eval_g(n, xx.data(), true, m, g.data()));
    return g;
  };
  const auto lagrangian_gradient = [&](const Eigen::VectorXd& xx) {
    Eigen::VectorXd grad(n);
    EXPECT_TRUE(tnlp->eval_grad_f(n, xx.data(), true, grad.data()));
    std::vector<double> v(nnz_jac);
    EXPECT_TRUE(tnlp->eval_jac_g(n, xx.data(), true, m, nnz_jac, nullptr, nullptr, v.data()));
    grad *= obj_factor;
    for (Index e = 0; e < nnz_jac; ++e) grad(jc[e]) += v[e] * lambda(jr[e]);
    return grad;
  };
  const double h = 1e-6;
  double jac_err = 0.0, hess_err = 0.0;
  for (Index j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    jac_err = std::max(jac_err, ((constraints(xp) - constraints(xm)) / (2 * h) - J.col(j)).cwiseAbs().maxCoeff());
    hess_err = std::max(hess_err, ((lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * h) - H.col(j)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(jac_err, 1e-6 * (1.0 + J.cwiseAbs().maxCoeff())) << J.cwiseAbs().maxCoeff();
  EXPECT_LT(hess_err, 1e-6 * (1.0 + H.cwiseAbs().maxCoeff())) << H.cwiseAbs().maxCoeff();
}

TEST(IpoptNlp, HoverIsTheSolution) {
  // At rest, level, at the target, no wind: x_k = x0, u_k = 0 is feasible with zero cost.
  // From the default start (which is that point) and from a perturbed one.
  State x0 = State::Zero();
  x0.head<3>() = Vector3(1.0, -2.0, 1.5);
  Problem p = make_problem(x0, x0, InputVector::Zero(), DisturbanceVector::Zero(), 30);
  p.qp.terminal.active = true;
  p.qp.terminal.level = 0.01;
  auto solver = make_ipopt_nlp_solver(nlp_settings());
  Sol perturbed;
  perturbed.resize_like(p.qp);
  for (int k = 0; k <= 30; ++k) {
    perturbed.x[k] = x0;
    perturbed.x[k](state_index::kPhi) = 0.1 * std::sin(k);
    perturbed.x[k](state_index::kZ) += 0.2 * std::cos(k);
    if (k < 30) perturbed.u[k] = InputVector(0.3, -0.2, 0.1, 0.4) * std::cos(0.5 * k);
  }
  for (const Sol* start : std::initializer_list<const Sol*>{nullptr, &perturbed}) {
    Sol sol;
    const SolveResult r = solver->solve(p.qp, dynamics(), p.d, start, sol);
    ASSERT_TRUE(r.ok()) << to_string(r.status) << " " << r.detail;
    double du = 0.0, dx = 0.0;
    for (int k = 0; k < 30; ++k) du = std::max(du, sol.u[k].cwiseAbs().maxCoeff());
    for (int k = 0; k <= 30; ++k) dx = std::max(dx, (sol.x[k] - x0).cwiseAbs().maxCoeff());
    EXPECT_LT(du, 1e-8) << (start ? "perturbed start" : "default start");
    EXPECT_LT(dx, 1e-8) << (start ? "perturbed start" : "default start");
    EXPECT_LT(r.residuals.max(), 1e-6);
  }
}

TEST(IpoptNlp, FarFromHoverTheAnswerSatisfiesTheNonlinearDynamics) {
  const Problem p = far_problem();
  auto solver = make_ipopt_nlp_solver(nlp_settings());
  Sol sol;
  const SolveResult r = solver->solve(p.qp, dynamics(), p.d, nullptr, sol);
  ASSERT_EQ(r.error, SolveError::kNone);
  ASSERT_EQ(r.status, SolveStatus::kSolved) << r.detail;
  EXPECT_LT(defect(sol, p.d), 1e-8);
  EXPECT_LT(r.residuals.max(), 1e-6);
  EXPECT_EQ(sol.x[0], p.qp.x0);
  // The reported residuals are those of the QP linearised at the answer.
  Qp lin = p.qp;
  linearize_about(lin, sol, p.d);
  EXPECT_DOUBLE_EQ(r.residuals.max(), ocp::kkt_residuals(lin, sol).max());
  EXPECT_NEAR(r.objective, ocp::objective(p.qp, sol), 1e-12 * (1.0 + std::abs(r.objective)));
  // What makes the problem what it claims. Nonlinear: the QP with phi linearised about the
  // start (the first real-time iteration's QP) has another answer, and that answer violates phi.
  {
    Qp first = p.qp;
    Sol around;
    around.resize_like(first);
    for (auto& x : around.x) x = first.x0;
    linearize_about(first, around, p.d);
    Sol qp_sol;
    ASSERT_TRUE(make_solver<NX>(SolverKind::kRiccati, SolverSettings{})->solve(first, nullptr, qp_sol).ok());
    EXPECT_GT(max_diff_u(qp_sol, sol), 0.1);
    EXPECT_GT(defect(qp_sol, p.d), 1e-2);
  }
  // The terminal set binds, the halfplane is violated (softly) at k = 1 and binds at k = 2.
  EXPECT_GT(sol.mu_terminal, 1e-2);
  const State e = sol.x[30] - p.qp.terminal.center;
  EXPECT_NEAR(e.dot(p.qp.terminal.P * e), p.qp.terminal.level, 1e-7);
  EXPECT_GT(sol.s[1](0), 1e-3);
  EXPECT_NEAR(sol.mu_g[1](0), 1e3, 1e-3);  // a positive slack: the multiplier is the L1 weight
  EXPECT_NEAR(sol.x[2](state_index::kY), -0.325, 1e-8);
  EXPECT_GT(sol.mu_g[2](0), 1.0);
  std::printf("  far problem, cold: %d iterations, %.1f ms\n", r.iterations, r.solve_time_ms);
}

void expect_agrees_with_sqp(const Problem& p, const char* what) {
  auto solver = make_ipopt_nlp_solver(nlp_settings());
  Sol sol;
  const SolveResult r = solver->solve(p.qp, dynamics(), p.d, nullptr, sol);
  ASSERT_TRUE(r.ok()) << what << ": " << to_string(r.status) << " " << r.detail;
  EXPECT_LT(r.residuals.max(), 1e-6) << what;
  const SqpOutcome sqp = gauss_newton_sqp(p, 100);
  ASSERT_TRUE(sqp.qps_ok) << what;
  ASSERT_LT(sqp.last_step, 1e-10) << what << ": the SQP did not converge in " << sqp.iterations;
  EXPECT_LT(defect(sqp.sol, p.d), 1e-9) << what;
  const double du0 = (sqp.sol.u[0] - sol.u[0]).cwiseAbs().maxCoeff();
  EXPECT_LE(du0, 1e-5) << what;  // [N]
  EXPECT_LE(max_diff_u(sqp.sol, sol), 1e-5) << what;
  EXPECT_LE(max_diff_x(sqp.sol, sol), 1e-5) << what;
  std::printf("  %s: SQP %d iterations, |du_0| = %.3g N, max |dx| = %.3g, max |du| = %.3g\n", what,
              sqp.iterations, du0, max_diff_x(sqp.sol, sol), max_diff_u(sqp.sol, sol));
}

TEST(IpoptNlp, AgreesWithTheGaussNewtonSqpFarFromHover) { expect_agrees_with_sqp(far_problem(), "far"); }

TEST(IpoptNlp, AgreesWithTheGaussNewtonSqpOnAClimbAlongAHalfplane) {
  const Problem p = climb_problem();
  expect_agrees_with_sqp(p, "climb");
  // The halfplane binds (the target lies beyond it).
  auto solver = make_ipopt_nlp_solver(nlp_settings());
  Sol sol;
  ASSERT_TRUE(solver->solve(p.qp, dynamics(), p.d, nullptr, sol).ok());
  EXPECT_NEAR(sol.x[30](state_index::kX), 1.1, 1e-6);
  EXPECT_GT(sol.mu_g[30](0), 1e-2);
}

TEST(IpoptNlp, WarmStartFromTheAnswerTakesFewerIterations) {
  const Problem p = far_problem();
  auto solver = make_ipopt_nlp_solver(nlp_settings());
  Sol cold, warm;
  const SolveResult rc = solver->solve(p.qp, dynamics(), p.d, nullptr, cold);
  ASSERT_TRUE(rc.ok()) << rc.detail;
  const SolveResult rw = solver->solve(p.qp, dynamics(), p.d, &cold, warm);
  ASSERT_TRUE(rw.ok()) << rw.detail;
  EXPECT_LT(rw.iterations, rc.iterations);
  EXPECT_LE(max_diff_u(cold, warm), 1e-6);
  EXPECT_LT(rw.residuals.max(), 1e-6);
  // warm_start off: the start's primal part only, so more iterations than with its multipliers.
  SolverSettings no_warm = nlp_settings();
  no_warm.warm_start = false;
  Sol primal_only;
  const SolveResult rp = make_ipopt_nlp_solver(no_warm)->solve(p.qp, dynamics(), p.d, &cold, primal_only);
  ASSERT_TRUE(rp.ok()) << rp.detail;
  EXPECT_GT(rp.iterations, rw.iterations);
  EXPECT_LE(max_diff_u(cold, primal_only), 1e-6);
  std::printf("  far problem: cold %d iterations %.1f ms, warm %d iterations %.1f ms, primal-only start %d iterations\n",
              rc.iterations, rc.solve_time_ms, rw.iterations, rw.solve_time_ms, rp.iterations);
  // A start of another horizon is dropped (cold start), and says so.
  Problem shorter = far_problem();
  shorter.qp.resize(20);
  shorter.qp.horizon = 20;
  Sol s20;
  const SolveResult r20 = solver->solve(shorter.qp, dynamics(), shorter.d, &cold, s20);
  EXPECT_EQ(r20.error, SolveError::kNone);
  EXPECT_NE(r20.detail.find("start ignored"), std::string::npos) << r20.detail;
}

TEST(IpoptNlp, BadInputIsAnErrorAndAnIterationLimitAStatus) {
  auto solver = make_ipopt_nlp_solver(nlp_settings());
  Sol sol;
  {
    Problem p = far_problem();
    p.qp.x0(3) = std::nan("");
    SolveResult r;
    ASSERT_NO_THROW(r = solver->solve(p.qp, dynamics(), p.d, nullptr, sol));
    EXPECT_EQ(r.error, SolveError::kInvalidProblem);
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.detail.empty());
  }
  {
    Problem p = far_problem();
    p.d(1) = std::numeric_limits<double>::infinity();
    SolveResult r;
    ASSERT_NO_THROW(r = solver->solve(p.qp, dynamics(), p.d, nullptr, sol));
    EXPECT_EQ(r.error, SolveError::kInvalidProblem);
  }
  {
    Problem p = far_problem();
    p.qp.stages[4].resize_general(2);
    p.qp.stages[4].soft.resize(1);  // row counts differ
    SolveResult r;
    ASSERT_NO_THROW(r = solver->solve(p.qp, dynamics(), p.d, nullptr, sol));
    EXPECT_EQ(r.error, SolveError::kInvalidProblem);
  }
  {
    SolverSettings one = nlp_settings();
    one.max_iterations = 1;
    const Problem p = far_problem();
    SolveResult r;
    ASSERT_NO_THROW(r = make_ipopt_nlp_solver(one)->solve(p.qp, dynamics(), p.d, nullptr, sol));
    EXPECT_EQ(r.error, SolveError::kNone);
    EXPECT_EQ(r.status, SolveStatus::kIterationLimit) << r.detail;
    EXPECT_EQ(sol.x.size(), 31u);
  }
  // The solver object is still good after all that.
  const Problem p = far_problem();
  EXPECT_TRUE(solver->solve(p.qp, dynamics(), p.d, nullptr, sol).ok());
}

TEST(IpoptNlp, QuietUnlessVerbose) {
  const Problem p = climb_problem();
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  {
    auto solver = make_ipopt_nlp_solver(nlp_settings());
    Sol sol;
    solver->solve(p.qp, dynamics(), p.d, nullptr, sol);
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(IpoptNlp, SolvesInThreadsAlongsideTheQpBackend) {
  // Two NLP solver objects and one Ipopt QP solver object in three threads: they share the
  // process-wide lock around MUMPS (without it, concurrent factorisations crash the process).
  const Problem p = climb_problem();
  Qp qp = p.qp;
  Sol around;
  around.resize_like(qp);
  for (auto& x : around.x) x = qp.x0;
  linearize_about(qp, around, p.d);
  Sol reference;
  ASSERT_TRUE(make_ipopt_nlp_solver(nlp_settings())->solve(p.qp, dynamics(), p.d, nullptr, reference).ok());
  std::vector<Sol> answers(2);
  std::vector<int> nlp_ok(2, 0);
  int qp_ok = 0;
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      auto solver = make_ipopt_nlp_solver(nlp_settings());
      for (int i = 0; i < 2; ++i) nlp_ok[t] += solver->solve(p.qp, dynamics(), p.d, nullptr, answers[t]).ok();
    });
  threads.emplace_back([&] {
    auto solver = make_ipopt_solver<NX>(SolverSettings{});
    Sol sol;
    for (int i = 0; i < 20; ++i) qp_ok += solver->solve(qp, nullptr, sol).ok();
  });
  for (auto& th : threads) th.join();
  EXPECT_EQ(qp_ok, 20);
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(nlp_ok[t], 2);
    EXPECT_EQ(max_diff_u(answers[t], reference), 0.0) << "a solve depends on nothing but its data";
  }
}

}  // namespace
}  // namespace quadmpc::solvers
