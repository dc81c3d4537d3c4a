// Solver-independent pieces of the OCP QP: sizing, objective, KKT residuals, validation.
// The multiplier convention is the one documented on OcpSolution in ocp_qp.hpp.
#include "quadmpc/ocp/ocp_qp.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <sstream>

namespace quadmpc::ocp {

namespace {

bool is_soft(double weight) { return weight > 0.0; }

/// max(a, b) that keeps a NaN from either side (std::max drops a NaN in its second argument,
/// which would let a NaN iterate pass the check).
double worst(double a, double b) { return (b > a || std::isnan(b)) ? b : a; }

/// |v|_inf of a (possibly empty) vector expression; NaN if an entry is NaN.
template <typename Derived>
double inf_norm(const Eigen::MatrixBase<Derived>& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().template maxCoeff<Eigen::PropagateNaN>();
}

/// Records a violation v >= 0 of an inequality constraint into r.primal.
void add_primal(KktResiduals& r, double violation) { r.primal = worst(r.primal, violation); }

/// Dual feasibility and complementarity of one inequality "value <= 0" with multiplier mu.
void add_inequality(KktResiduals& r, double mu, double value) {
  r.dual = worst(r.dual, worst(0.0, -mu));
  r.primal = worst(r.primal, worst(0.0, value));
  r.complementarity = worst(r.complementarity, std::abs(mu * value));
}

/// Lower/upper bound residuals of z in [lb, ub]; adds the multipliers' gradient to grad.
/// Infinite bounds contribute nothing (their multipliers are zero by convention).
template <int n>
void add_bounds(KktResiduals& r, const Eigen::Matrix<double, n, 1>& z,
                const Eigen::Matrix<double, n, 1>& lb, const Eigen::Matrix<double, n, 1>& ub,
                const Eigen::Matrix<double, n, 1>& mu_lb, const Eigen::Matrix<double, n, 1>& mu_ub,
                Eigen::Matrix<double, n, 1>& grad) {
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(lb(i))) {
      add_inequality(r, mu_lb(i), lb(i) - z(i));
      grad(i) -= mu_lb(i);
    }
    if (std::isfinite(ub(i))) {
      add_inequality(r, mu_ub(i), z(i) - ub(i));
      grad(i) += mu_ub(i);
    }
  }
}

/// x * 0 is 0 for finite x and NaN for NaN or +-inf, so the sum is 0 exactly when every entry is
/// finite (no overflow, unlike summing the entries). Four independent sums over the plain
/// matrix's contiguous data keep the additions in flight (one sum is a chain of dependent adds).
bool all_finite(const auto& m) {
  const double* p = m.data();
  const Eigen::Index n = m.size();
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  const Eigen::Index n4 = n - n % 4;
  Eigen::Index i = 0;
  for (; i < n4; i += 4) {
    a0 += p[i] * 0.0;
    a1 += p[i + 1] * 0.0;
    a2 += p[i + 2] * 0.0;
    a3 += p[i + 3] * 0.0;
  }
  for (; i < n; ++i) a0 += p[i] * 0.0;
  return (a0 + a1) + (a2 + a3) == 0.0;
}

/// Symmetry within a relative tolerance (data typed or computed in double): the largest
/// |m(i, j) - m(j, i)| at most 1e-9 (1 + the largest |m(i, j)|). Exactly symmetric data (the
/// common case) is recognised by comparisons alone; false on a NaN.
template <int n>
bool is_symmetric(const Eigen::Matrix<double, n, n>& m) {
  bool exact = true;
  for (int j = 1; j < n; ++j) {
    for (int i = 0; i < j; ++i) exact &= m(i, j) == m(j, i);
  }
  if (exact) return !std::isnan(m.diagonal().sum());
  const double scale = 1.0 + m.cwiseAbs().maxCoeff();
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale;
}

}  // namespace

template <int NX>
void BasicOcpSolution<NX>::resize_like(const BasicOcpQp<NX>& qp) {
  using Stage = BasicStage<NX>;
  const int N = qp.horizon;
  assert(N >= 0 && static_cast<int>(qp.stages.size()) >= N + 1);
  x.resize(N + 1);
  u.resize(N);
  s.resize(N + 1);
  pi.resize(N);
  mu_x_lb.resize(N + 1);
  mu_x_ub.resize(N + 1);
  mu_u_lb.resize(N);
  mu_u_ub.resize(N);
  mu_g.resize(N + 1);
  mu_s.resize(N + 1);
  nu.resize(N);
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const int ng = st.num_general();
    x[k].setZero();
    s[k].setZero(ng);
    mu_x_lb[k].setZero();
    mu_x_ub[k].setZero();
    mu_g[k].setZero(ng);
    mu_s[k].setZero(ng);
    if (k < N) {
      u[k].setZero();
      pi[k].setZero();
      mu_u_lb[k].setZero();
      mu_u_ub[k].setZero();
      nu[k].setZero(st.num_equality());
    }
  }
  lam0.setZero();
  mu_terminal = 0.0;
}

template <int NX>
double objective(const BasicOcpQp<NX>& qp, const BasicOcpSolution<NX>& sol) {
  QUADMPC_MODEL_TYPES(NX);
  using Stage = BasicStage<NX>;
  using TerminalSet [[maybe_unused]] = BasicTerminalSet<NX>;
  const int N = qp.horizon;
  double f = 0.0;
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const StateVector& x = sol.x[k];
    f += 0.5 * x.dot(st.Q.lazyProduct(x)) + st.q.dot(x);
    if (k < N) {
      const InputVector& u = sol.u[k];
      f += 0.5 * u.dot(st.R.lazyProduct(u)) + st.r.dot(u);
    }
    for (int i = 0; i < st.num_general(); ++i)
      if (is_soft(st.soft(i))) f += st.soft(i) * sol.s[k](i);
  }
  return f;
}

double KktResiduals::max() const {
  return worst(worst(stationarity, primal), worst(dual, complementarity));
}

template <int NX>
KktResiduals kkt_residuals(const BasicOcpQp<NX>& qp, const BasicOcpSolution<NX>& sol) {
  QUADMPC_MODEL_TYPES(NX);
  using Stage = BasicStage<NX>;
  using TerminalSet [[maybe_unused]] = BasicTerminalSet<NX>;
  const int N = qp.horizon;
  assert(static_cast<int>(sol.x.size()) == N + 1 && static_cast<int>(sol.u.size()) == N);
  KktResiduals r;

  // Initial condition x_0 = x0.
  r.primal = worst(r.primal, inf_norm(sol.x[0] - qp.x0));

  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const StateVector& x = sol.x[k];
    const int ng = st.num_general();
    const bool terminal = (k == N);
    assert(sol.s[k].size() == ng && sol.mu_g[k].size() == ng && sol.mu_s[k].size() == ng);
    assert(terminal || sol.nu[k].size() == st.num_equality());

    // Gradients of the Lagrangian in x_k and u_k, accumulated term by term.
    // (lazyProduct: coefficient-wise fixed-size products, not Eigen's general GEMV kernel.)
    StateVector gx = st.q;
    gx.noalias() += st.Q.lazyProduct(x);
    InputVector gu = InputVector::Zero();
    if (k == 0) gx -= sol.lam0;
    if (k > 0) gx -= sol.pi[k - 1];
    if (!terminal) {
      const InputVector& u = sol.u[k];
      gu = st.r;
      gu.noalias() += st.R.lazyProduct(u);
      gu.noalias() += st.B.transpose().lazyProduct(sol.pi[k]);
      gx.noalias() += st.A.transpose().lazyProduct(sol.pi[k]);
      // Dynamics x_{k+1} = A x + B u + b.
      StateVector dyn = st.b - sol.x[k + 1];
      dyn.noalias() += st.A.lazyProduct(x);
      dyn.noalias() += st.B.lazyProduct(u);
      r.primal = worst(r.primal, inf_norm(dyn));
      add_bounds<kInputs>(r, u, st.u_lb, st.u_ub, sol.mu_u_lb[k], sol.mu_u_ub[k], gu);
      // Input equalities E u = e.
      const int ne = st.num_equality();
      if (ne > 0) {
        gu.noalias() += st.E.transpose().lazyProduct(sol.nu[k]);
        EqualityVector eq = -st.e;
        eq.noalias() += st.E.lazyProduct(u);
        r.primal = worst(r.primal, inf_norm(eq));
      }
    }
    if (k > 0) add_bounds<kStates>(r, x, st.x_lb, st.x_ub, sol.mu_x_lb[k], sol.mu_x_ub[k], gx);

    // General rows G x + D u - s <= g, their slacks, and stationarity in s.
    for (int i = 0; i < ng; ++i) {
      double row = st.G.row(i).dot(x) - sol.s[k](i) - st.g(i);
      if (!terminal) row += st.D.row(i).dot(sol.u[k]);
      const double mu = sol.mu_g[k](i);
      add_inequality(r, mu, row);
      gx += mu * st.G.row(i).transpose();
      if (!terminal) gu += mu * st.D.row(i).transpose();
      if (is_soft(st.soft(i))) {
        add_inequality(r, sol.mu_s[k](i), -sol.s[k](i));  // s >= 0
        r.stationarity = worst(r.stationarity, std::abs(st.soft(i) - mu - sol.mu_s[k](i)));
      } else {
        add_primal(r, std::abs(sol.s[k](i)));  // hard row: s = 0, mu_s unused
      }
    }

    // Terminal ellipsoid (x_N - c)'P(x_N - c) <= level.
    if (terminal && qp.terminal.active) {
      const TerminalSet& ts = qp.terminal;
      const StateVector e = x - ts.center;
      const StateVector Pe = ts.P * e;
      add_inequality(r, sol.mu_terminal, e.dot(Pe) - ts.level);
      gx += 2.0 * sol.mu_terminal * Pe;
    }

    r.stationarity = worst(r.stationarity, worst(inf_norm(gx), inf_norm(gu)));
  }
  return r;
}

template <int NX>
std::string validate(const BasicOcpQp<NX>& qp, std::span<const std::uint8_t> checked) {
  QUADMPC_MODEL_TYPES(NX);
  using Stage = BasicStage<NX>;
  using TerminalSet [[maybe_unused]] = BasicTerminalSet<NX>;
  // The stream is made only when a check fails (constructing one costs more than the checks).
  std::optional<std::ostringstream> stream;
  const auto err = [&]() -> std::ostringstream& {
    if (!stream) stream.emplace();
    return *stream;
  };
  const int N = qp.horizon;
  if (N < 1) {
    err() << "horizon must be >= 1, got " << N;
    return err().str();
  }
  if (static_cast<int>(qp.stages.size()) < N + 1) {
    err() << "stages: expected at least N + 1 = " << N + 1 << " entries, got " << qp.stages.size();
    return err().str();
  }
  if (!qp.x0.allFinite()) return "x0: not finite";

  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const bool terminal = (k == N);
    auto fail = [&](const std::string& what) {
      err() << "stages[" << k << "]." << what;
      return err().str();
    };
    const std::uint8_t known = static_cast<std::size_t>(k) < checked.size() ? checked[k] : 0;
    const bool weights_known = (known & kCheckedWeights) != 0;
    const bool dynamics_known = (known & kCheckedDynamics) != 0;
    const int ng = st.num_general();
    if (st.G.rows() != ng || st.soft.size() != ng || (!terminal && st.D.rows() != ng)) {
      std::ostringstream what;
      what << "G, D, g, soft: row counts differ (G " << st.G.rows() << ", D " << st.D.rows()
           << ", g " << ng << ", soft " << st.soft.size() << ")";
      return fail(what.str());
    }
    if (!(weights_known || all_finite(st.Q)) || !all_finite(st.q)) return fail("Q, q: not finite");
    if (!weights_known && !is_symmetric(st.Q)) return fail("Q: not symmetric");
    if (!all_finite(st.G) || !all_finite(st.g)) return fail("G, g: not finite");
    if (!all_finite(st.soft) || (ng > 0 && (st.soft.array() < 0.0).any()))
      return fail("soft: expected finite weights >= 0");
    if (k > 0 && !(st.x_lb.array() <= st.x_ub.array()).all())
      return fail("x_lb, x_ub: expected x_lb <= x_ub (and no NaN)");
    if (k > 0 && ((st.x_lb.array() == kInf).any() || (st.x_ub.array() == -kInf).any()))
      return fail("x_lb, x_ub: a lower bound of +inf or an upper bound of -inf");
    if (terminal) continue;
    if (!(dynamics_known || (all_finite(st.A) && all_finite(st.B))) || !all_finite(st.b))
      return fail("A, B, b: not finite");
    if (!(weights_known || all_finite(st.R)) || !all_finite(st.r)) return fail("R, r: not finite");
    if (!weights_known && !is_symmetric(st.R)) return fail("R: not symmetric");
    if (!all_finite(st.D)) return fail("D: not finite");
    if (!(st.u_lb.array() <= st.u_ub.array()).all())
      return fail("u_lb, u_ub: expected u_lb <= u_ub (and no NaN)");
    if ((st.u_lb.array() == kInf).any() || (st.u_ub.array() == -kInf).any())
      return fail("u_lb, u_ub: a lower bound of +inf or an upper bound of -inf");
    if (st.E.rows() != st.num_equality()) {
      std::ostringstream what;
      what << "E, e: row counts differ (E " << st.E.rows() << ", e " << st.num_equality() << ")";
      return fail(what.str());
    }
    if (!(dynamics_known || all_finite(st.E)) || !all_finite(st.e)) return fail("E, e: not finite");
  }

  const TerminalSet& ts = qp.terminal;
  if (ts.active) {
    if (!ts.P.allFinite() || !ts.center.allFinite()) return "terminal: P, center not finite";
    if (!is_symmetric(ts.P)) return "terminal.P: not symmetric";
    if (!(std::isfinite(ts.level) && ts.level > 0.0)) {
      err() << "terminal.level: expected a finite level > 0, got " << ts.level;
      return err().str();
    }
  }
  return {};
}

#define QUADMPC_OCP_INSTANTIATE(NX)                                                        \
  template struct BasicOcpSolution<NX>;                                                    \
  template double objective(const BasicOcpQp<NX>&, const BasicOcpSolution<NX>&);           \
  template KktResiduals kkt_residuals(const BasicOcpQp<NX>&, const BasicOcpSolution<NX>&); \
  template std::string validate(const BasicOcpQp<NX>&, std::span<const std::uint8_t>);
QUADMPC_OCP_INSTANTIATE(kPaperStates)
QUADMPC_OCP_INSTANTIATE(kFullStates)
#undef QUADMPC_OCP_INSTANTIATE

}  // namespace quadmpc::ocp
