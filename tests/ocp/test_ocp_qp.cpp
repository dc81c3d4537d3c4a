// OcpQp helpers: sizes, objective, KKT residuals at known optima, validation.
//
// Known optima are built "inversely": fix the inequality multipliers we want, move their
// gradient into the cost (linear terms, and 2 mu P for the terminal ellipsoid), solve the
// remaining equality-constrained QP through its dense KKT system, and then place the
// inequality's bound exactly at the optimum (active) or away from it (inactive). The result
// is an exact KKT point of the original problem, with multipliers in OcpSolution's convention.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "quadmpc/common/random.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"

namespace quadmpc::ocp {
namespace {

constexpr double kTol = 1e-9;   // residuals at exact optima (dense LU, well scaled data)
constexpr double kBump = 1e-3;  // size of the perturbations that must show up

/// A small random but well-conditioned QP: dynamics, initial state, input equalities.
OcpQp make_random_qp(int N, std::uint64_t seed) {
  Random rng(seed);
  OcpQp qp;
  qp.resize(N);
  for (int i = 0; i < kStates; ++i) qp.x0(i) = rng.uniform(-1, 1);
  for (int k = 0; k <= N; ++k) {
    Stage& st = qp.stages[k];
    st.A = StateMatrix::Identity();
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j < kStates; ++j) st.A(i, j) += 0.1 * rng.uniform(-1, 1);
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j < kInputs; ++j) st.B(i, j) = rng.uniform(-1, 1);
    for (int i = 0; i < kStates; ++i) st.b(i) = 0.1 * rng.uniform(-1, 1);
    StateMatrix M;
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j < kStates; ++j) M(i, j) = 0.3 * rng.uniform(-1, 1);
    st.Q = StateMatrix::Identity() + M * M.transpose();
    for (int i = 0; i < kStates; ++i) st.q(i) = rng.uniform(-1, 1);
    st.R = 0.5 * InputWeightMatrix::Identity();
    for (int i = 0; i < kInputs; ++i) st.r(i) = rng.uniform(-1, 1);
  }
  // One input equality on stage 1 (a yaw-torque-like row).
  qp.stages[1].resize_equality(1);
  qp.stages[1].E << 1, -1, 1, -1;
  qp.stages[1].e << 0.2;
  return qp;
}

/// Solves the equality part of qp (x_0 = x0, dynamics, E u = e; every inequality ignored) by
/// the dense KKT system and returns x, u, pi, lam0, nu in OcpSolution's convention.
OcpSolution solve_equality_qp(const OcpQp& qp) {
  const int N = qp.horizon;
  const int nz = kStates * (N + 1) + kInputs * N;
  int nc = kStates * (N + 1);
  for (int k = 0; k < N; ++k) nc += qp.stages[k].num_equality();
  auto xi = [&](int k) { return kStates * k; };
  auto ui = [&](int k) { return kStates * (N + 1) + kInputs * k; };

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nz, nz), C = Eigen::MatrixXd::Zero(nc, nz);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(nz), d = Eigen::VectorXd::Zero(nc);
  // Constraint rows c(z) = C z - d, entering L as y'(C z - d): the signs below are exactly
  // those of pi'(A x + B u + b - x+), lam0'(x0 - x_0) and nu'(E u - e).
  int row = 0;
  C.block(row, xi(0), kStates, kStates) = -StateMatrix::Identity();
  d.segment(row, kStates) = -qp.x0;
  row += kStates;
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    H.block(xi(k), xi(k), kStates, kStates) = st.Q;
    h.segment(xi(k), kStates) = st.q;
    if (k == N) break;
    H.block(ui(k), ui(k), kInputs, kInputs) = st.R;
    h.segment(ui(k), kInputs) = st.r;
    C.block(row, xi(k), kStates, kStates) = st.A;
    C.block(row, ui(k), kStates, kInputs) = st.B;
    C.block(row, xi(k + 1), kStates, kStates) = -StateMatrix::Identity();
    d.segment(row, kStates) = -st.b;
    row += kStates;
  }
  for (int k = 0; k < N; ++k) {
    const Stage& st = qp.stages[k];
    const int ne = st.num_equality();
    if (ne == 0) continue;
    C.block(row, ui(k), ne, kInputs) = st.E;
    d.segment(row, ne) = st.e;
    row += ne;
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nz + nc, nz + nc);
  K.topLeftCorner(nz, nz) = H;
  K.topRightCorner(nz, nc) = C.transpose();
  K.bottomLeftCorner(nc, nz) = C;
  Eigen::VectorXd rhs(nz + nc);
  rhs << -h, d;
  const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);

  OcpSolution out;
  out.resize_like(qp);
  for (int k = 0; k <= N; ++k) out.x[k] = sol.segment(xi(k), kStates);
  for (int k = 0; k < N; ++k) out.u[k] = sol.segment(ui(k), kInputs);
  row = nz;
  out.lam0 = sol.segment(row, kStates);
  row += kStates;
  for (int k = 0; k < N; ++k, row += kStates) out.pi[k] = sol.segment(row, kStates);
  for (int k = 0; k < N; ++k) {
    const int ne = qp.stages[k].num_equality();
    if (ne == 0) continue;
    out.nu[k] = sol.segment(row, ne);
    row += ne;
  }
  return out;
}

void expect_zero(const KktResiduals& r, double tol = kTol) {
  EXPECT_LT(r.stationarity, tol);
  EXPECT_LT(r.primal, tol);
  EXPECT_LT(r.dual, tol);
  EXPECT_LT(r.complementarity, tol);
}

// ---------------------------------------------------------------- sizes and objective

TEST(OcpSolution, ResizeLikeSizesEveryVector) {
  OcpQp qp = make_random_qp(4, 1);
  qp.stages[2].resize_general(3);
  qp.stages[4].resize_general(2);
  OcpSolution sol;
  sol.resize_like(qp);
  EXPECT_EQ(sol.x.size(), 5u);
  EXPECT_EQ(sol.u.size(), 4u);
  EXPECT_EQ(sol.pi.size(), 4u);
  EXPECT_EQ(sol.s.size(), 5u);
  EXPECT_EQ(sol.mu_x_lb.size(), 5u);
  EXPECT_EQ(sol.mu_x_ub.size(), 5u);
  EXPECT_EQ(sol.mu_u_lb.size(), 4u);
  EXPECT_EQ(sol.mu_u_ub.size(), 4u);
  EXPECT_EQ(sol.mu_g.size(), 5u);
  EXPECT_EQ(sol.mu_s.size(), 5u);
  EXPECT_EQ(sol.nu.size(), 4u);
  EXPECT_EQ(sol.s[2].size(), 3);
  EXPECT_EQ(sol.mu_g[4].size(), 2);
  EXPECT_EQ(sol.mu_s[0].size(), 0);
  EXPECT_EQ(sol.nu[1].size(), 1);
  EXPECT_EQ(sol.nu[0].size(), 0);
  EXPECT_EQ(sol.mu_terminal, 0.0);

  // Resizing again to a shorter horizon zeroes what was there.
  sol.x[0].setOnes();
  sol.mu_terminal = 3.0;
  qp.resize(2);
  sol.resize_like(qp);
  EXPECT_EQ(sol.x.size(), 3u);
  EXPECT_EQ(sol.x[0].norm(), 0.0);
  EXPECT_EQ(sol.mu_terminal, 0.0);
}

TEST(Objective, MatchesHandComputation) {
  OcpQp qp;
  qp.resize(1);
  qp.stages[0].Q = 2.0 * StateMatrix::Identity();
  qp.stages[0].q.setConstant(1.0);
  qp.stages[0].R = 4.0 * InputWeightMatrix::Identity();
  qp.stages[0].r.setConstant(-1.0);
  qp.stages[1].Q = StateMatrix::Identity();
  qp.stages[1].resize_general(2);
  qp.stages[1].soft << 10.0, 0.0;  // only the soft row is penalised
  OcpSolution sol;
  sol.resize_like(qp);
  sol.x[0].setConstant(1.0);  // 1/2 * 2 * 10 + 10 = 20
  sol.u[0].setConstant(0.5);  // 1/2 * 4 * 4 * 0.25 - 2 = 0
  sol.x[1].setConstant(2.0);  // 1/2 * 40 = 20
  sol.s[1] << 0.25, 7.0;      // 10 * 0.25 = 2.5, the hard row's value is not a cost
  EXPECT_DOUBLE_EQ(objective(qp, sol), 42.5);
}

TEST(KktResiduals, MaxIsTheLargestComponent) {
  KktResiduals r{0.1, 0.4, 0.2, 0.3};
  EXPECT_EQ(r.max(), 0.4);
  r.complementarity = 5.0;
  EXPECT_EQ(r.max(), 5.0);
}

// ---------------------------------------------------------------- equality optimum

TEST(KktResiduals, ZeroAtEqualityConstrainedOptimum) {
  const OcpQp qp = make_random_qp(3, 2);
  const OcpSolution sol = solve_equality_qp(qp);
  expect_zero(kkt_residuals(qp, sol));
}

TEST(KktResiduals, EachPerturbationShowsInItsComponent) {
  const OcpQp qp = make_random_qp(3, 3);
  const OcpSolution opt = solve_equality_qp(qp);

  {  // a dynamics multiplier: stationarity only
    OcpSolution sol = opt;
    sol.pi[1](4) += kBump;
    const KktResiduals r = kkt_residuals(qp, sol);
    EXPECT_GE(r.stationarity, kBump - kTol);  // at least the -pi_1 term in x_2
    EXPECT_LT(r.primal, kTol);
  }
  {  // lam0 enters stationarity in x_0
    OcpSolution sol = opt;
    sol.lam0(0) -= kBump;
    EXPECT_NEAR(kkt_residuals(qp, sol).stationarity, kBump, kTol);
  }
  {  // an equality multiplier
    OcpSolution sol = opt;
    sol.nu[1](0) += kBump;
    EXPECT_NEAR(kkt_residuals(qp, sol).stationarity, kBump, kTol);
  }
  {  // a state: dynamics violated (and stationarity, since x enters the cost)
    OcpSolution sol = opt;
    sol.x[2](3) += kBump;
    EXPECT_GT(kkt_residuals(qp, sol).primal, 0.5 * kBump);
  }
  {  // initial state of the problem: primal only
    OcpQp p = qp;
    p.x0(5) += kBump;
    const KktResiduals r = kkt_residuals(p, opt);
    EXPECT_NEAR(r.primal, kBump, kTol);
    EXPECT_LT(r.stationarity, kTol);
  }
  {  // affine dynamics term: primal only
    OcpQp p = qp;
    p.stages[2].b(9) -= kBump;
    const KktResiduals r = kkt_residuals(p, opt);
    EXPECT_NEAR(r.primal, kBump, kTol);
    EXPECT_LT(r.stationarity, kTol);
  }
  {  // input equality right-hand side: primal only
    OcpQp p = qp;
    p.stages[1].e(0) += kBump;
    const KktResiduals r = kkt_residuals(p, opt);
    EXPECT_NEAR(r.primal, kBump, kTol);
    EXPECT_LT(r.stationarity, kTol);
  }
  {  // a linear cost term: stationarity only
    OcpQp p = qp;
    p.stages[3].q(2) += kBump;
    const KktResiduals r = kkt_residuals(p, opt);
    EXPECT_NEAR(r.stationarity, kBump, kTol);
    EXPECT_LT(r.primal, kTol);
  }
}

// ---------------------------------------------------------------- bounds

TEST(KktResiduals, InfiniteBoundsAndStageZeroStateBoundsContributeNothing) {
  OcpQp qp = make_random_qp(3, 4);
  const OcpSolution sol = solve_equality_qp(qp);
  // No state bounds exist at k = 0 (x_0 is fixed): a bound there is ignored.
  qp.stages[0].x_lb = sol.x[0].array() + 1.0;
  qp.stages[2].u_ub.setConstant(kInf);
  qp.stages[2].u_lb.setConstant(-kInf);
  expect_zero(kkt_residuals(qp, sol));
}

/// The optimum of qp with an input upper bound u_k(i) <= ub carrying multiplier mu.
struct BoundCase {
  OcpQp qp;
  OcpSolution sol;
};
BoundCase make_input_bound_case(double mu, double offset) {
  BoundCase c{make_random_qp(3, 5), {}};
  const int k = 1, i = 2;
  c.qp.stages[k].r(i) += mu;  // mu_u_ub'(u - ub) moved into the cost
  c.sol = solve_equality_qp(c.qp);
  c.qp.stages[k].r(i) -= mu;
  c.qp.stages[k].u_ub(i) = c.sol.u[k](i) + offset;  // offset 0: active
  c.qp.stages[k].u_lb(i) = c.sol.u[k](i) - 10.0;    // finite, inactive, mu 0
  c.sol.mu_u_ub[k](i) = mu;
  return c;
}

TEST(KktResiduals, ActiveInputBound) {
  const BoundCase c = make_input_bound_case(0.7, 0.0);
  expect_zero(kkt_residuals(c.qp, c.sol));

  BoundCase v = c;  // bound tightened below the solution: primal
  v.qp.stages[1].u_ub(2) -= kBump;
  const KktResiduals r = kkt_residuals(v.qp, v.sol);
  EXPECT_NEAR(r.primal, kBump, kTol);
  EXPECT_LT(r.stationarity, kTol);
  EXPECT_LT(r.dual, kTol);
  EXPECT_NEAR(r.complementarity, 0.7 * kBump, kTol);
}

TEST(KktResiduals, NegativeMultiplierIsDualInfeasibility) {
  const BoundCase c = make_input_bound_case(-0.7, 0.0);
  const KktResiduals r = kkt_residuals(c.qp, c.sol);
  EXPECT_NEAR(r.dual, 0.7, kTol);
  EXPECT_LT(r.stationarity, kTol);
  EXPECT_LT(r.primal, kTol);
  EXPECT_LT(r.complementarity, kTol);
}

TEST(KktResiduals, MultiplierOnInactiveBoundIsComplementarity) {
  const BoundCase c = make_input_bound_case(0.7, 0.5);
  const KktResiduals r = kkt_residuals(c.qp, c.sol);
  EXPECT_NEAR(r.complementarity, 0.35, kTol);
  EXPECT_LT(r.stationarity, kTol);
  EXPECT_LT(r.primal, kTol);
  EXPECT_LT(r.dual, kTol);
}

TEST(KktResiduals, ActiveStateBoundsBothSides) {
  OcpQp qp = make_random_qp(3, 6);
  qp.stages[2].q(6) += 0.4;  // mu_x_ub(6) = 0.4 at k = 2
  qp.stages[3].q(7) -= 0.3;  // mu_x_lb(7) = 0.3 at k = N: mu_lb'(lb - x) has gradient -mu
  OcpSolution sol = solve_equality_qp(qp);
  qp.stages[2].q(6) -= 0.4;
  qp.stages[3].q(7) += 0.3;
  qp.stages[2].x_ub(6) = sol.x[2](6);
  qp.stages[3].x_lb(7) = sol.x[3](7);
  sol.mu_x_ub[2](6) = 0.4;
  sol.mu_x_lb[3](7) = 0.3;
  expect_zero(kkt_residuals(qp, sol));

  // Forgetting the multiplier leaves stationarity; a violated bound shows as primal.
  OcpSolution no_mu = sol;
  no_mu.mu_x_lb[3](7) = 0.0;
  EXPECT_NEAR(kkt_residuals(qp, no_mu).stationarity, 0.3, kTol);
  OcpQp violated = qp;
  violated.stages[2].x_ub(6) -= kBump;
  EXPECT_NEAR(kkt_residuals(violated, sol).primal, kBump, kTol);
}

// ---------------------------------------------------------------- general rows and slacks

/// Stage-2 general rows: row 0 hard (mu_g = mu_hard, active), row 1 soft with weight w and
/// multiplier mu_soft (slack > 0 when mu_soft == w, slack 0 when mu_soft < w).
struct RowCase {
  OcpQp qp;
  OcpSolution sol;
};
RowCase make_row_case(double mu_hard, double w, double mu_soft, double slack) {
  RowCase c{make_random_qp(3, 7), {}};
  Stage& st = c.qp.stages[2];
  st.resize_general(2);
  st.G.row(0) << 1, -1, 0, 0, 0, 0, 0, 0, 0, 0;
  st.D.row(0) << 0, 0.5, 0, 0;
  st.G.row(1) << 0, 0, 1, 0, 0, 0, 0.2, 0, 0, 0;
  st.D.row(1) << 0.1, 0, 0, 0;
  st.soft << 0.0, w;
  const StateVector q_saved = st.q;
  const InputVector r_saved = st.r;
  st.q += mu_hard * st.G.row(0).transpose() + mu_soft * st.G.row(1).transpose();
  st.r += mu_hard * st.D.row(0).transpose() + mu_soft * st.D.row(1).transpose();
  c.sol = solve_equality_qp(c.qp);
  st.q = q_saved;
  st.r = r_saved;
  const StateVector& x = c.sol.x[2];
  const InputVector& u = c.sol.u[2];
  c.sol.s[2] << 0.0, slack;
  st.g(0) = st.G.row(0).dot(x) + st.D.row(0).dot(u);
  st.g(1) = st.G.row(1).dot(x) + st.D.row(1).dot(u) - slack;
  c.sol.mu_g[2] << mu_hard, mu_soft;
  c.sol.mu_s[2] << 0.0, w - mu_soft;
  return c;
}

TEST(KktResiduals, SoftRowWithPositiveSlack) {
  const RowCase c = make_row_case(0.6, 2.0, 2.0, 0.3);
  expect_zero(kkt_residuals(c.qp, c.sol));

  RowCase neg = c;  // mu_s > 0 on a positive slack: complementarity
  neg.sol.mu_s[2](1) = 0.5;
  const KktResiduals r = kkt_residuals(neg.qp, neg.sol);
  EXPECT_NEAR(r.stationarity, 0.5, kTol);  // w - mu_g - mu_s
  EXPECT_NEAR(r.complementarity, 0.15, kTol);
}

TEST(KktResiduals, SoftRowHoldingExactly) {
  const RowCase c = make_row_case(0.6, 2.0, 0.8, 0.0);
  expect_zero(kkt_residuals(c.qp, c.sol));

  RowCase neg = c;  // a negative slack: primal (s >= 0)
  neg.sol.s[2](1) = -kBump;
  neg.qp.stages[2].g(1) += kBump;  // keep the row itself satisfied with equality
  const KktResiduals r = kkt_residuals(neg.qp, neg.sol);
  EXPECT_NEAR(r.primal, kBump, kTol);
  EXPECT_LT(r.stationarity, kTol);
}

TEST(KktResiduals, HardRowNeedsZeroSlackAndHoldsTheRow) {
  const RowCase c = make_row_case(0.6, 2.0, 2.0, 0.3);
  RowCase slack = c;  // a slack on a hard row is a violation
  slack.sol.s[2](0) = kBump;
  slack.qp.stages[2].g(0) -= kBump;
  EXPECT_NEAR(kkt_residuals(slack.qp, slack.sol).primal, kBump, kTol);

  RowCase viol = c;  // the row itself violated
  viol.qp.stages[2].g(0) -= kBump;
  const KktResiduals r = kkt_residuals(viol.qp, viol.sol);
  EXPECT_NEAR(r.primal, kBump, kTol);
  EXPECT_NEAR(r.complementarity, 0.6 * kBump, kTol);
  EXPECT_LT(r.stationarity, kTol);

  RowCase neg = c;  // negative row multiplier
  neg.sol.mu_g[2](0) = -0.6;
  EXPECT_NEAR(kkt_residuals(neg.qp, neg.sol).dual, 0.6, kTol);

  RowCase hard_mu_s = c;  // mu_s of a hard row is unused
  hard_mu_s.sol.mu_s[2](0) = 123.0;
  expect_zero(kkt_residuals(hard_mu_s.qp, hard_mu_s.sol));
}

TEST(KktResiduals, TerminalStageRowIgnoresD) {
  OcpQp qp = make_random_qp(3, 8);
  qp.stages[3].resize_general(1);
  qp.stages[3].G(0, 0) = 1.0;
  qp.stages[3].D.setConstant(1e6);  // unused at stage N
  qp.stages[3].q(0) += 0.25;
  OcpSolution sol = solve_equality_qp(qp);
  qp.stages[3].q(0) -= 0.25;
  qp.stages[3].g(0) = sol.x[3](0);
  sol.mu_g[3](0) = 0.25;
  expect_zero(kkt_residuals(qp, sol));
}

// ---------------------------------------------------------------- terminal ellipsoid

TEST(KktResiduals, ActiveTerminalEllipsoid) {
  OcpQp qp = make_random_qp(3, 9);
  StateMatrix P = StateMatrix::Identity();
  P(0, 1) = P(1, 0) = 0.3;
  P(6, 6) = 4.0;
  const StateVector c = StateVector::Constant(0.1);
  const double mu = 0.5;
  // mu ((x - c)'P(x - c) - level) adds 2 mu P to the Hessian and -2 mu P c to q_N.
  Stage& last = qp.stages[3];
  const StateMatrix Q_saved = last.Q;
  const StateVector q_saved = last.q;
  last.Q += 2.0 * mu * P;
  last.q -= 2.0 * mu * P * c;
  OcpSolution sol = solve_equality_qp(qp);
  last.Q = Q_saved;
  last.q = q_saved;
  qp.terminal.active = true;
  qp.terminal.P = P;
  qp.terminal.center = c;
  const StateVector e = sol.x[3] - c;
  qp.terminal.level = e.dot(P * e);
  sol.mu_terminal = mu;
  ASSERT_GT(qp.terminal.level, 0.0);
  expect_zero(kkt_residuals(qp, sol));

  OcpSolution wrong_mu = sol;  // 2 mu P (x_N - c) missing its share
  wrong_mu.mu_terminal = 0.0;
  EXPECT_NEAR(kkt_residuals(qp, wrong_mu).stationarity,
              (2.0 * mu * P * e).lpNorm<Eigen::Infinity>(), kTol);

  OcpQp smaller = qp;  // level shrunk: primal
  smaller.terminal.level -= kBump;
  const KktResiduals r = kkt_residuals(smaller, sol);
  EXPECT_NEAR(r.primal, kBump, kTol);
  EXPECT_NEAR(r.complementarity, mu * kBump, kTol);

  OcpSolution negative = sol;
  negative.mu_terminal = -0.1;
  EXPECT_NEAR(kkt_residuals(qp, negative).dual, 0.1, kTol);

  OcpQp inactive = qp;  // inactive set: neither its gradient nor its residuals count
  inactive.terminal.active = false;
  inactive.terminal.level = -1.0;
  const KktResiduals ri = kkt_residuals(inactive, sol);
  EXPECT_NEAR(ri.stationarity, (2.0 * mu * P * e).lpNorm<Eigen::Infinity>(), kTol);
  EXPECT_LT(ri.primal, kTol);
  EXPECT_LT(ri.complementarity, kTol);
}

// ---------------------------------------------------------------- NaN in the solution

/// Calls f(value) for every scalar of sol (the fields kkt_residuals reads).
template <typename F>
void for_each_entry(OcpSolution& sol, F&& f) {
  const auto all = [&](auto& vs) {
    for (auto& v : vs)
      for (Eigen::Index i = 0; i < v.size(); ++i) f(v(i));
  };
  all(sol.x);
  all(sol.u);
  all(sol.s);
  all(sol.pi);
  all(sol.mu_x_lb);
  all(sol.mu_x_ub);
  all(sol.mu_u_lb);
  all(sol.mu_u_ub);
  all(sol.mu_g);
  all(sol.mu_s);
  all(sol.nu);
  for (Eigen::Index i = 0; i < sol.lam0.size(); ++i) f(sol.lam0(i));
  f(sol.mu_terminal);
}

TEST(KktResiduals, ANaNAnywhereInTheSolutionIsNotAKktPoint) {
  // Every entry the check reads, one at a time: the largest residual must come out NaN (a NaN
  // must never be dropped by a max and leave a residual that passes a tolerance).
  RowCase c = make_row_case(0.6, 2.0, 2.0, 0.3);
  Stage& st = c.qp.stages[1];  // finite bounds on both sides, so their multipliers are read
  st.x_lb.setConstant(-1e3);
  st.x_ub.setConstant(1e3);
  st.u_lb.setConstant(-1e3);
  st.u_ub.setConstant(1e3);
  c.qp.terminal.active = true;
  c.qp.terminal.P = StateMatrix::Identity();
  c.qp.terminal.center = c.sol.x[3];
  c.qp.terminal.level = 1.0;
  ASSERT_LT(kkt_residuals(c.qp, c.sol).max(), 1e3);
  int entries = 0, read = 0;
  for_each_entry(c.sol, [&](double& v) {
    const double saved = v;
    v = std::nan("");
    const KktResiduals r = kkt_residuals(c.qp, c.sol);
    v = saved;
    ++entries;
    // Entries the check does not read (stage-0 state bound multipliers, the unused mu_s of a
    // hard row, the multipliers of infinite bounds) may stay finite; every other one is NaN.
    read += std::isnan(r.max());
  });
  // x: 4 x 10, u: 3 x 4, s: 2, pi: 3 x 10, lam0: 10, nu: 1, mu_g: 2, mu_s: 1 (the soft row),
  // stage-1 bound multipliers 2 x 10 + 2 x 4, mu_terminal: 1.
  EXPECT_EQ(read, 40 + 12 + 2 + 30 + 10 + 1 + 2 + 1 + 28 + 1) << "of " << entries << " entries";
}

// ---------------------------------------------------------------- validate

TEST(Validate, AcceptsWellFormedProblem) {
  OcpQp qp = make_random_qp(3, 10);
  qp.stages[1].resize_general(2);
  qp.stages[1].soft << 0.0, 5.0;
  qp.stages[2].x_ub.setConstant(1.0);
  qp.stages[0].u_lb.setConstant(-1.0);
  qp.terminal.active = true;
  qp.terminal.level = 0.01;
  EXPECT_EQ(validate(qp), "");
}

TEST(Validate, RejectsEachIllFormedField) {
  const OcpQp good = make_random_qp(3, 11);
  auto expect_bad = [&](auto mutate, const std::string& fragment) {
    OcpQp qp = good;
    mutate(qp);
    const std::string msg = validate(qp);
    EXPECT_NE(msg.find(fragment), std::string::npos) << "got: '" << msg << "'";
  };
  expect_bad([](OcpQp& qp) { qp.horizon = 0; }, "horizon");
  expect_bad([](OcpQp& qp) { qp.horizon = 7; }, "stages");
  expect_bad([](OcpQp& qp) { qp.x0(3) = std::nan(""); }, "x0");
  expect_bad([](OcpQp& qp) { qp.stages[1].A(0, 0) = std::nan(""); }, "stages[1].A");
  expect_bad([](OcpQp& qp) { qp.stages[0].B(0, 0) = kInf; }, "stages[0].A, B, b");
  expect_bad([](OcpQp& qp) { qp.stages[3].q(0) = std::nan(""); }, "stages[3].Q, q");
  expect_bad([](OcpQp& qp) { qp.stages[2].Q(0, 1) += 1.0; }, "stages[2].Q: not symmetric");
  expect_bad([](OcpQp& qp) { qp.stages[2].R(0, 3) += 1.0; }, "stages[2].R: not symmetric");
  expect_bad([](OcpQp& qp) { qp.stages[2].x_lb(4) = 2.0, qp.stages[2].x_ub(4) = 1.0; },
             "stages[2].x_lb");
  expect_bad([](OcpQp& qp) { qp.stages[2].u_ub(1) = std::nan(""); }, "stages[2].u_lb");
  expect_bad([](OcpQp& qp) { qp.stages[1].x_lb(0) = kInf; }, "+inf");
  expect_bad([](OcpQp& qp) {
    qp.stages[1].resize_general(3);
    qp.stages[1].g.resize(2);
  }, "row counts differ");
  expect_bad([](OcpQp& qp) {
    qp.stages[1].resize_general(3);
    qp.stages[1].D.resize(1, kInputs);
  }, "row counts differ");
  expect_bad([](OcpQp& qp) {
    qp.stages[1].resize_general(1);
    qp.stages[1].g(0) = std::nan("");
  }, "G, g");
  expect_bad([](OcpQp& qp) {
    qp.stages[1].resize_general(1);
    qp.stages[1].soft(0) = -1.0;
  }, "soft");
  expect_bad([](OcpQp& qp) { qp.stages[1].E.resize(2, kInputs); }, "E, e: row counts differ");
  expect_bad([](OcpQp& qp) { qp.stages[1].e(0) = std::nan(""); }, "E, e: not finite");
  expect_bad([](OcpQp& qp) {
    qp.terminal.active = true;
    qp.terminal.level = 0.0;
  }, "terminal.level");
  expect_bad([](OcpQp& qp) {
    qp.terminal.active = true;
    qp.terminal.level = 1.0;
    qp.terminal.P(0, 2) = 0.5;
  }, "terminal.P");
}

TEST(Validate, CheckedPartsAreTrustedAndEverythingElseIsStillChecked) {
  // checked[k] flags parts a caller validated before (bitwise the same data): their
  // finiteness and symmetry checks are skipped, every other check still runs.
  const OcpQp good = make_random_qp(4, 12);
  const double nan = std::nan("");
  std::vector<std::uint8_t> checked(5, kCheckedWeights | kCheckedDynamics);
  OcpQp qp = good;
  qp.stages[1].A(0, 0) = nan;
  qp.stages[1].B(0, 0) = nan;
  qp.stages[1].E(0, 0) = nan;
  qp.stages[2].Q(0, 1) += 1.0;
  qp.stages[2].R(0, 0) = nan;
  EXPECT_EQ(validate(qp, checked), "");
  checked[1] = kCheckedWeights;  // A, B, E of stage 1 not trusted
  EXPECT_EQ(validate(qp, checked), "stages[1].A, B, b: not finite");
  checked[1] = kCheckedDynamics;
  checked[2] = kCheckedDynamics;  // Q, R of stage 2 not trusted
  EXPECT_EQ(validate(qp, checked), "stages[2].Q: not symmetric");
  EXPECT_NE(validate(qp), "");  // without flags: everything checked
  // Not covered by the flags: the vectors, bounds and row counts.
  std::vector<std::uint8_t> all(5, kCheckedWeights | kCheckedDynamics);
  OcpQp vec = good;
  vec.stages[3].b(2) = nan;
  EXPECT_EQ(validate(vec, all), "stages[3].A, B, b: not finite");
  vec = good;
  vec.stages[3].q(2) = nan;
  EXPECT_EQ(validate(vec, all), "stages[3].Q, q: not finite");
  vec = good;
  vec.stages[1].e(0) = nan;
  EXPECT_EQ(validate(vec, all), "stages[1].E, e: not finite");
  vec = good;
  vec.stages[1].E.resize(2, kInputs);
  EXPECT_NE(validate(vec, all).find("row counts differ"), std::string::npos);
}

TEST(Validate, IgnoresUnusedTerminalParts) {
  OcpQp qp = make_random_qp(3, 12);
  // Stage N's dynamics, inputs and equalities are unused; so is an inactive terminal set.
  qp.stages[3].A(0, 0) = std::nan("");
  qp.stages[3].u_lb(0) = std::nan("");
  qp.stages[3].resize_general(1);
  qp.stages[3].D.resize(0, kInputs);
  qp.terminal.P(0, 0) = std::nan("");
  EXPECT_EQ(validate(qp), "");
  // State bounds at k = 0 do not exist either.
  qp.stages[0].x_lb(0) = std::nan("");
  EXPECT_EQ(validate(qp), "");
}

}  // namespace
}  // namespace quadmpc::ocp
