#include "solvers/qp_examples.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace quadmpc::solvers::test {

namespace {

using ocp::OcpQp;
using ocp::OcpSolution;
using M = HoverModel;

constexpr double kActive = 1e-5;  // a constraint within this of its bound counts as active

StateVector state(double x, double y, double z, double vx = 0, double vy = 0, double vz = 0,
                  double phi = 0, double theta = 0) {
  StateVector s = StateVector::Zero();
  s << x, y, z, vx, vy, vz, phi, theta, 0, 0;
  return s;
}

/// Dynamics and the cost sum x'Qx/2 + u'Ru/2 (+ x_N'Q x_N/2), no constraints.
OcpQp base_problem(int N, const StateVector& x0) {
  const HoverModel model = hover_model();
  OcpQp qp;
  qp.resize(N);
  qp.x0 = x0;
  for (int k = 0; k <= N; ++k) {
    ocp::Stage& st = qp.stages[k];
    st.A = model.A;
    st.B = model.B;
    st.Q = model.Q;
    st.R = model.R;
  }
  return qp;
}

/// The paper's box constraints: |u_i| <= m g / 4 and |phi|, |theta| <= 0.5 for k >= 1.
void add_boxes(OcpQp& qp, bool inputs, bool tilt) {
  for (int k = 0; k <= qp.horizon; ++k) {
    ocp::Stage& st = qp.stages[k];
    if (inputs && k < qp.horizon) {
      st.u_lb.setConstant(-M::kInputBound);
      st.u_ub.setConstant(M::kInputBound);
    }
    if (tilt && k > 0) {
      for (int i : {state_index::kPhi, state_index::kTheta}) {
        st.x_lb(i) = -M::kTiltBound;
        st.x_ub(i) = M::kTiltBound;
      }
    }
  }
}

/// The obstacle halfplane n'(p - c) >= r with n = (p_start - c)/|p_start - c|, written as a
/// general row -n'p <= -(r + n'c) on stages first..N, with L1 weight (0: hard).
void add_halfplane(OcpQp& qp, double cx, double cy, double r, const StateVector& p_start,
                   double weight, int first = 1) {
  Eigen::Vector2d n(p_start(0) - cx, p_start(1) - cy);
  n.normalize();
  for (int k = first; k <= qp.horizon; ++k) {
    ocp::Stage& st = qp.stages[k];
    const int i = st.num_general();
    // Append a row without losing the previous ones (fixed-capacity storage).
    ocp::GeneralStateMatrix G = st.G;
    ocp::GeneralInputMatrix D = st.D;
    ocp::GeneralVector g = st.g, soft = st.soft;
    st.resize_general(i + 1);
    st.G.topRows(i) = G;
    st.D.topRows(i) = D;
    st.g.head(i) = g;
    st.soft.head(i) = soft;
    st.G(i, state_index::kX) = -n(0);
    st.G(i, state_index::kY) = -n(1);
    st.g(i) = -(r + n(0) * cx + n(1) * cy);
    st.soft(i) = weight;
  }
}

/// Yaw torque kappa (F1 - F2 + F3 - F4) held at zero on every stage.
void add_yaw_equality(OcpQp& qp) {
  for (int k = 0; k < qp.horizon; ++k) {
    qp.stages[k].resize_equality(1);
    qp.stages[k].E << 1, -1, 1, -1;
    qp.stages[k].e << 0;
  }
}

void add_terminal(OcpQp& qp, double level) {
  const StateMatrix P = dare(hover_model());
  qp.stages[qp.horizon].Q = P;  // terminal cost V_f = e'Pe/2 with the LQR matrix
  qp.terminal.active = true;
  qp.terminal.P = P;
  qp.terminal.center.setZero();
  qp.terminal.level = level;
}

// ---------------------------------------------------------------- checks

std::string any_input_bound_active(const OcpQp& qp, const OcpSolution& sol) {
  for (int k = 0; k < qp.horizon; ++k)
    for (int i = 0; i < kInputs; ++i) {
      const ocp::Stage& st = qp.stages[k];
      if (std::abs(sol.u[k](i) - st.u_ub(i)) < kActive && sol.mu_u_ub[k](i) > kActive) return "";
      if (std::abs(sol.u[k](i) - st.u_lb(i)) < kActive && sol.mu_u_lb[k](i) > kActive) return "";
    }
  return "no input bound is active with a positive multiplier";
}

std::string any_tilt_bound_active(const OcpQp& qp, const OcpSolution& sol) {
  for (int k = 1; k <= qp.horizon; ++k)
    for (int i : {state_index::kPhi, state_index::kTheta}) {
      const ocp::Stage& st = qp.stages[k];
      if (std::abs(sol.x[k](i) - st.x_ub(i)) < kActive && sol.mu_x_ub[k](i) > kActive) return "";
      if (std::abs(sol.x[k](i) - st.x_lb(i)) < kActive && sol.mu_x_lb[k](i) > kActive) return "";
    }
  return "no tilt bound is active with a positive multiplier";
}

double max_slack(const OcpQp& qp, const OcpSolution& sol) {
  double s = 0.0;
  for (int k = 0; k <= qp.horizon; ++k)
    if (sol.s[k].size() > 0) s = std::max(s, sol.s[k].maxCoeff());
  return s;
}

/// Some general row holds with equality (after its slack) and carries a positive multiplier.
bool any_row_active(const OcpQp& qp, const OcpSolution& sol) {
  for (int k = 0; k <= qp.horizon; ++k) {
    const ocp::Stage& st = qp.stages[k];
    for (int i = 0; i < st.num_general(); ++i) {
      double v = st.G.row(i).dot(sol.x[k]) - sol.s[k](i) - st.g(i);
      if (k < qp.horizon) v += st.D.row(i).dot(sol.u[k]);
      if (std::abs(v) < kActive && sol.mu_g[k](i) > kActive) return true;
    }
  }
  return false;
}

std::string slack_positive(const OcpQp& qp, const OcpSolution& sol) {
  const double s = max_slack(qp, sol);
  if (s < 1e-2) return "largest slack " + std::to_string(s) + ", expected a violation > 0.01";
  if (!any_row_active(qp, sol)) return "no soft row is active";
  return "";
}

std::string exact_penalty_holds(const OcpQp& qp, const OcpSolution& sol) {
  const double s = max_slack(qp, sol);
  if (s > kActive) return "largest slack " + std::to_string(s) + ", expected 0 (exact penalty)";
  if (!any_row_active(qp, sol)) return "no row is active";
  return "";
}

std::string no_slack(const OcpQp& qp, const OcpSolution& sol) {
  const double s = max_slack(qp, sol);
  return s > kActive ? "largest slack " + std::to_string(s) + ", expected 0" : "";
}

std::string hard_row_active(const OcpQp& qp, const OcpSolution& sol) {
  return any_row_active(qp, sol) ? "" : "no hard row is active with a positive multiplier";
}

std::string terminal_active(const OcpQp& qp, const OcpSolution& sol) {
  const StateVector e = sol.x[qp.horizon] - qp.terminal.center;
  const double v = e.dot(qp.terminal.P * e);
  std::ostringstream os;
  if (std::abs(v - qp.terminal.level) > kActive * (1.0 + qp.terminal.level))
    os << "terminal value " << v << " is not at the level " << qp.terminal.level << "; ";
  if (sol.mu_terminal < kActive) os << "terminal multiplier " << sol.mu_terminal << " not > 0";
  return os.str();
}

std::string yaw_equality_active(const OcpQp& qp, const OcpSolution& sol) {
  double nu = 0.0;
  for (int k = 0; k < qp.horizon; ++k) {
    if (std::abs(qp.stages[k].E.row(0).dot(sol.u[k])) > kActive) return "E u != 0";
    nu = std::max(nu, std::abs(sol.nu[k](0)));
  }
  return nu > kActive ? "" : "the yaw equality carries no multiplier (not binding)";
}

std::string all_of(const OcpQp& qp, const OcpSolution& sol,
                   std::initializer_list<std::string (*)(const OcpQp&, const OcpSolution&)> fs) {
  std::string out;
  for (auto f : fs) out += f(qp, sol);
  return out;
}

}  // namespace

HoverModel hover_model() {
  HoverModel m;
  StateMatrix Ac = StateMatrix::Zero();
  InputMatrix Bc = InputMatrix::Zero();
  using namespace state_index;
  Ac(kX, kVx) = Ac(kY, kVy) = Ac(kZ, kVz) = 1.0;
  Ac(kVx, kTheta) = M::kGravity;
  Ac(kVy, kPhi) = -M::kGravity;
  Ac(kPhi, kPhiDot) = Ac(kTheta, kThetaDot) = 1.0;
  Bc.row(kVz).setConstant(1.0 / M::kMass);
  Bc(kPhiDot, 1) = M::kArm / M::kInertia;
  Bc(kPhiDot, 3) = -M::kArm / M::kInertia;
  Bc(kThetaDot, 2) = M::kArm / M::kInertia;
  Bc(kThetaDot, 0) = -M::kArm / M::kInertia;
  m.A = StateMatrix::Identity() + M::kDt * Ac;
  m.B = M::kDt * Bc;
  return m;
}

StateMatrix dare(const HoverModel& model) {
  const StateMatrix& A = model.A;
  const InputMatrix& B = model.B;
  StateMatrix P = model.Q;
  for (int it = 0; it < 100000; ++it) {
    const InputWeightMatrix H = model.R + B.transpose() * P * B;
    const GainMatrix K = H.llt().solve(B.transpose() * P * A);
    StateMatrix next = model.Q + A.transpose() * P * (A - B * K);
    next = 0.5 * (next + next.transpose());
    const double change = (next - P).cwiseAbs().maxCoeff();
    P = next;
    if (change < 1e-12 * (1.0 + P.cwiseAbs().maxCoeff())) break;
  }
  return P;
}

LqrReference lqr_reference(const OcpQp& qp) {
  const int N = qp.horizon;
  LqrReference ref;
  ref.K.resize(N);
  std::vector<InputVector> kff(N);
  StateMatrix P = qp.stages[N].Q;
  StateVector p = qp.stages[N].q;
  for (int k = N - 1; k >= 0; --k) {
    const ocp::Stage& st = qp.stages[k];
    const InputWeightMatrix H = st.R + st.B.transpose() * P * st.B;
    const Eigen::LLT<InputWeightMatrix> llt(H);
    const StateVector Pb_p = P * st.b + p;
    ref.K[k] = llt.solve(st.B.transpose() * P * st.A);
    kff[k] = llt.solve(st.r + st.B.transpose() * Pb_p);
    const StateMatrix Pk = st.Q + st.A.transpose() * P * (st.A - st.B * ref.K[k]);
    p = st.q + st.A.transpose() * Pb_p - ref.K[k].transpose() * (st.r + st.B.transpose() * Pb_p);
    P = 0.5 * (Pk + Pk.transpose());
  }
  ref.x.resize(N + 1);
  ref.u.resize(N);
  ref.x[0] = qp.x0;
  for (int k = 0; k < N; ++k) {
    const ocp::Stage& st = qp.stages[k];
    ref.u[k] = -ref.K[k] * ref.x[k] - kff[k];
    ref.x[k + 1] = st.A * ref.x[k] + st.B * ref.u[k] + st.b;
  }
  return ref;
}

template <int NX>
double residual_scale(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>& sol) {
  double s = 0.0;
  auto upd = [&](const auto& v) {
    if (v.size() > 0) s = std::max(s, v.cwiseAbs().maxCoeff());
  };
  for (int k = 0; k <= qp.horizon; ++k) {
    const auto& st = qp.stages[k];
    upd(st.q);
    upd(st.soft);
    upd(sol.mu_g[k]);
    upd(sol.mu_s[k]);
    upd(sol.mu_x_lb[k]);
    upd(sol.mu_x_ub[k]);
    if (k < qp.horizon) {
      upd(st.r);
      upd(sol.pi[k]);
      upd(sol.mu_u_lb[k]);
      upd(sol.mu_u_ub[k]);
      upd(sol.nu[k]);
    }
  }
  upd(sol.lam0);
  s = std::max(s, std::abs(sol.mu_terminal));
  return 1.0 + s;
}

template double residual_scale(const ocp::BasicOcpQp<kPaperStates>&, const ocp::BasicOcpSolution<kPaperStates>&);
template double residual_scale(const ocp::BasicOcpQp<kFullStates>&, const ocp::BasicOcpSolution<kFullStates>&);

std::vector<QpExample> all_qp_examples() {
  std::vector<QpExample> out;
  for (int N : {10, 30}) {
    const std::string tag = "_N" + std::to_string(N);
    auto add = [&](std::string name, OcpQp qp, auto check) {
      QpExample ex;
      ex.name = std::move(name) + tag;
      ex.qp = std::move(qp);
      ex.check = check;
      out.push_back(std::move(ex));
    };

    {  // (a) unconstrained: LQR
      QpExample ex;
      ex.name = "unconstrained" + tag;
      ex.qp = base_problem(N, state(1.0, -0.5, 0.3, 0.2, 0.0, -0.1, 0.05, -0.02));
      ex.unconstrained = true;
      out.push_back(ex);
      // ... with affine terms: a reference to track (q = -Q x_ref), an input bias and a
      // constant dynamics offset (a wind-like acceleration on vx).
      ex.name = "unconstrained_affine" + tag;
      const StateVector x_ref = state(0.5, 0.5, 1.0);
      for (int k = 0; k <= N; ++k) {
        ocp::Stage& st = ex.qp.stages[k];
        st.q = -st.Q * x_ref;
        st.r << 0.01, -0.02, 0.0, 0.03;
        st.b(state_index::kVx) = 0.02;
      }
      out.push_back(ex);
    }
    {  // (b) inputs saturate: 2 m below the goal, thrust saturates
      OcpQp qp = base_problem(N, state(0.0, 0.0, -2.0));
      add_boxes(qp, true, true);
      add("input_bounds_active", qp, any_input_bound_active);
    }
    {  // (c) a far lateral goal with the paper's largest x-y weight (100, its Fig. 6): the
      // pitch hits |theta| <= 0.5
      OcpQp qp = base_problem(N, state(-6.0, 0.0, 0.0));
      for (int k = 0; k <= N; ++k)
        qp.stages[k].Q(state_index::kX, state_index::kX) =
            qp.stages[k].Q(state_index::kY, state_index::kY) = 100.0;
      add_boxes(qp, true, true);
      add("state_bounds_active", qp, any_tilt_bound_active);
    }
    const StateVector start = state(-2.5, 0.0, 0.0);
    {  // (d) heading through an obstacle's halfplane with a small L1 weight: it is violated
      OcpQp qp = base_problem(N, start);
      add_boxes(qp, true, true);
      add_halfplane(qp, -1.5, 0.2, 0.9, start, 0.5);
      add("soft_halfplane_violated", qp, slack_positive);
    }
    {  // (d') the same with a large weight: the exact penalty holds the row (slack 0)
      OcpQp qp = base_problem(N, start);
      add_boxes(qp, true, true);
      add_halfplane(qp, -1.5, 0.2, 0.9, start, 1000.0);
      add("soft_halfplane_exact", qp, exact_penalty_holds);
    }
    {  // (e) the same halfplane, hard
      OcpQp qp = base_problem(N, start);
      add_boxes(qp, true, true);
      add_halfplane(qp, -1.5, 0.2, 0.9, start, 0.0);
      add("hard_halfplane_active", qp, hard_row_active);
    }
    {  // (f) the terminal ellipsoid e'Pe <= c holds the final state
      OcpQp qp = base_problem(N, state(1.5, -1.0, 0.5));
      add_boxes(qp, true, true);
      add_terminal(qp, N == 10 ? 5.0 : 0.01);
      add("terminal_ellipsoid_active", qp, terminal_active);
    }
    {  // (g) the yaw torque held at zero against an input bias that would use it
      OcpQp qp = base_problem(N, state(0.5, 0.5, 0.0, 0, 0, 0, 0.1, -0.1));
      for (int k = 0; k < N; ++k) qp.stages[k].r << 0.05, -0.05, 0.05, -0.05;
      add_boxes(qp, true, true);
      add_yaw_equality(qp);
      add("input_equality_yaw", qp, yaw_equality_active);
    }
    {  // everything at once, as in the paper's stage 2: the goal inside the free region, a
      // lateral velocity pushing toward one of two side obstacles, yaw, terminal set and cost
      const StateVector side_start = state(-2.5, 0.0, 0.0, 0.0, 1.5);
      OcpQp qp = base_problem(N, side_start);
      add_boxes(qp, true, true);
      add_halfplane(qp, -2.5, 1.2, 0.5, side_start, 1000.0);   // y <= 0.7
      add_halfplane(qp, -2.5, -1.2, 0.5, side_start, 1000.0);  // y >= -0.7
      add_yaw_equality(qp);
      add_terminal(qp, N == 10 ? 20.0 : 0.5);
      add("mixed_stage2_like", qp, +[](const OcpQp& q, const OcpSolution& s) {
        return all_of(q, s, {no_slack, terminal_active});
      });
    }
    {  // (h) contradictory hard halfplanes x <= -1 and x >= 1 from stage 2 on
      OcpQp qp = base_problem(N, start);
      add_boxes(qp, true, true);
      add_halfplane(qp, 0.0, 0.0, 1.0, state(1.0, 0.0, 0.0), 0.0, 2);   // x >= 1
      add_halfplane(qp, 0.0, 0.0, 1.0, state(-1.0, 0.0, 0.0), 0.0, 2);  // x <= -1
      QpExample ex;
      ex.name = "infeasible_contradictory_halfplanes" + tag;
      ex.qp = qp;
      ex.expected_status = SolveStatus::kInfeasible;
      out.push_back(ex);
    }
    {  // (h') the start already inside an obstacle's hard halfplane (k = 0 included)
      OcpQp qp = base_problem(N, state(-1.8, 0.2, 0.0));
      add_boxes(qp, true, true);
      add_halfplane(qp, -1.5, 0.2, 0.9, start, 0.0, 0);
      QpExample ex;
      ex.name = "infeasible_start_inside_obstacle" + tag;
      ex.qp = qp;
      ex.expected_status = SolveStatus::kInfeasible;
      out.push_back(ex);
    }
  }
  return out;
}

}  // namespace quadmpc::solvers::test
