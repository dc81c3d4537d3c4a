#include "solvers/ipopt_nlp_tnlp.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <unsupported/Eigen/AutoDiff>

#include "quadmpc/model/linear_model.hpp"

namespace quadmpc::solvers::internal {

namespace {

using Ipopt::Index;
using Ipopt::Number;
using State = model::NonlinearModel::State;

constexpr int NX = kFullStates;
constexpr const int (&kPlantOf)[NX] = model::ModelStates<NX>::plant_index;
constexpr double kIpoptInf = 1e20;  // >= nlp_{lower,upper}_bound_inf (1e19): no bound (as the QP's TNLP)

double ipopt_bound(double b) {
  if (b == ocp::kInf) return kIpoptInf;
  if (b == -ocp::kInf) return -kIpoptInf;
  return b;
}

template <int n>
Eigen::Map<const Eigen::Matrix<double, n, 1>> seg(const double* x, int offset) {
  return Eigen::Map<const Eigen::Matrix<double, n, 1>>(x + offset);
}

/// Whether A(i, j) = d phi_i / d x_j can be nonzero: the attitude and rate columns, and the
/// constant part d(p+, v+)/d(p, v) = [I, dt I; 0, I] (NonlinearModel::linearize sets exactly these).
constexpr bool dynamics_entry(int i, int j) {
  return j >= kCurvedStateBegin || (i < kCurvedStateBegin && j == i) || (i < 3 && j == i + 3);
}

/// The start's stage-k general-row parts are usable when their sizes match.
bool rows_match(const ocp::BasicOcpSolution<NX>& w, const ocp::BasicStage<NX>& st, int k) {
  const int ng = st.num_general();
  return w.s[k].size() == ng && w.mu_g[k].size() == ng && w.mu_s[k].size() == ng;
}

/// The start has qp's horizon and a finite primal part (x, u; slacks are checked per stage).
bool primal_fits(const ocp::BasicOcpSolution<NX>& w, int N) {
  if (static_cast<int>(w.x.size()) != N + 1 || static_cast<int>(w.u.size()) != N) return false;
  for (const auto& x : w.x)
    if (!x.allFinite()) return false;
  for (const auto& u : w.u)
    if (!u.allFinite()) return false;
  return true;
}

/// The start's multipliers are sized like qp's, finite, and not all zero (a point made by
/// resize_like and filled with a primal guess only has all-zero multipliers).
bool multipliers_fit(const ocp::BasicOcpSolution<NX>& w, const ocp::BasicOcpQp<NX>& qp) {
  const int N = qp.horizon;
  const auto sized = [](const auto& v, int n) { return static_cast<int>(v.size()) == n; };
  if (!sized(w.pi, N) || !sized(w.nu, N) || !sized(w.mu_u_lb, N) || !sized(w.mu_u_ub, N) ||
      !sized(w.s, N + 1) || !sized(w.mu_g, N + 1) || !sized(w.mu_s, N + 1) ||
      !sized(w.mu_x_lb, N + 1) || !sized(w.mu_x_ub, N + 1))
    return false;
  bool any = w.lam0.any() || w.mu_terminal != 0.0;
  bool finite = w.lam0.allFinite() && std::isfinite(w.mu_terminal);
  const auto check = [&](const auto& v) {
    finite = finite && v.allFinite();
    any = any || (v.size() > 0 && v.any());
  };
  for (int k = 0; k <= N; ++k) {
    check(w.mu_x_lb[k]);
    check(w.mu_x_ub[k]);
    if (rows_match(w, qp.stages[k], k)) {
      check(w.mu_g[k]);
      check(w.mu_s[k]);
    }
    if (k < N) {
      check(w.pi[k]);
      check(w.mu_u_lb[k]);
      check(w.mu_u_ub[k]);
      check(w.nu[k]);
    }
  }
  return finite && any;
}

// Forward over forward: the inner scalar carries first derivatives in the ten curved variables,
// the outer one carries the derivatives of those, so the outer derivatives' inner derivatives
// are the second derivatives.
using Gradient = Eigen::Matrix<double, kCurvedVariables, 1>;
using AD1 = Eigen::AutoDiffScalar<Gradient>;
using AD1Gradient = Eigen::Matrix<AD1, kCurvedVariables, 1>;
using AD2 = Eigen::AutoDiffScalar<AD1Gradient>;

AD2 ad_constant(double v) { return AD2(AD1(v)); }

/// The curved variable j at value v: d/dz_j z_j = 1 at both levels, d^2 = 0.
AD2 ad_variable(double v, int j) {
  AD2 z(AD1(v, kCurvedVariables, j));
  z.derivatives()(j) = AD1(1.0);
  return z;
}

/// c a for a constant c, without arithmetic on the (zero) derivatives of c.
AD2 scaled(const AD2& a, double c) { return AD2(a.value() * c, a.derivatives() * c); }

using PlantAD = Eigen::Matrix<AD2, kPlantStates, 1>;

/// x + c k, entrywise.
PlantAD axpy(const PlantAD& x, double c, const PlantAD& k) {
  PlantAD out;
  for (int i = 0; i < kPlantStates; ++i) out(i) = x(i) + scaled(k(i), c);
  return out;
}

/// One period of RK4 steps in the plant's state order, forces F [N] and wind a held: the
/// integrator of NonlinearModel::step written once more for the nested scalar (its constant
/// step-size factors as doubles: a fifth faster than as nested constants).
PlantAD rk4_period(const plant::QuadrotorParams& prm, PlantAD x, const Eigen::Matrix<AD2, kInputs, 1>& F,
                   const Eigen::Matrix<AD2, 3, 1>& a, double dt, int substeps) {
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) {
    const PlantAD k1 = plant::dynamics<AD2>(prm, x, F, a);
    const PlantAD k2 = plant::dynamics<AD2>(prm, axpy(x, 0.5 * h, k1), F, a);
    const PlantAD k3 = plant::dynamics<AD2>(prm, axpy(x, 0.5 * h, k2), F, a);
    const PlantAD k4 = plant::dynamics<AD2>(prm, axpy(x, h, k3), F, a);
    for (int j = 0; j < kPlantStates; ++j)
      x(j) += scaled(k1(j) + scaled(k2(j), 2.0) + scaled(k3(j), 2.0) + k4(j), h / 6.0);
  }
  return x;
}

}  // namespace

State weighted_dynamics_hessian(const model::NonlinearModel& dynamics, const State& s,
                                const InputVector& u, const DisturbanceVector& d, const State& w,
                                CurvedHessian& H) {
  const plant::QuadrotorParams& prm = dynamics.params();
  PlantAD x;
  for (int i = 0; i < NX; ++i)
    x(kPlantOf[i]) = i >= kCurvedStateBegin ? ad_variable(s(i), i - kCurvedStateBegin) : ad_constant(s(i));
  Eigen::Matrix<AD2, kInputs, 1> F;
  for (int j = 0; j < kInputs; ++j) F(j) = ad_variable(u(j) + prm.hover_force(), kCurvedStates + j);
  Eigen::Matrix<AD2, 3, 1> a;
  for (int j = 0; j < 3; ++j) a(j) = ad_constant(d(j));
  const PlantAD xn = rk4_period(prm, x, F, a, dynamics.dt(), dynamics.substeps());

  State out;
  H.setZero();
  for (int i = 0; i < NX; ++i) {
    const AD2& y = xn(kPlantOf[i]);
    out(i) = y.value().value();
    if (w(i) == 0.0) continue;
    for (int j = 0; j < kCurvedVariables; ++j) H.row(j) += w(i) * y.derivatives()(j).derivatives().transpose();
  }
  // d/dz_l (d/dz_j y) and d/dz_j (d/dz_l y) are the same sum in another order: equal to rounding.
  H = 0.5 * (H + H.transpose()).eval();
  return out;
}

void NlpTnlp::set_problem(const OcpQp& qp, const model::NonlinearModel& dynamics,
                          const DisturbanceVector& d, const OcpSolution* start,
                          bool use_multipliers, OcpSolution& out) {
  const int N = qp.horizon;
  qp_ = &qp;
  dynamics_ = &dynamics;
  d_ = d;
  out_ = &out;
  finalized_ = false;
  start_ = start != nullptr && primal_fits(*start, N) ? start : nullptr;
  multipliers_ = start_ != nullptr && use_multipliers && multipliers_fit(*start_, qp);

  layout_.resize(N + 1);
  int var = 0;
  int row = kStates;  // rows 0..nx-1: x_0 = x0
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    StageLayout& L = layout_[k];
    L.x = var;
    var += kStates;
    if (k < N) {
      L.u = var;
      var += kInputs;
    }
    for (int i = 0; i < st.num_general(); ++i) L.slack[i] = st.soft(i) > 0.0 ? var++ : -1;
    L.dyn = row;
    if (k < N) row += kStates;
    L.gen = row;
    row += st.num_general();
    L.eq = row;
    if (k < N) row += st.num_equality();
  }
  terminal_row_ = qp.terminal.active ? row++ : -1;
  n_ = var;
  m_ = row;
  nnz_jac_ = 0;
  for_each_jacobian(nullptr, [this](int, int, double) { ++nnz_jac_; });
  nnz_hess_ = 0;
  for_each_hessian(nullptr, 1.0, nullptr, [this](int, int, double) { ++nnz_hess_; });
}

template <typename Emit>
void NlpTnlp::for_each_jacobian(const double* x, Emit&& emit) const {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  StateMatrix A = StateMatrix::Zero();
  InputMatrix B = InputMatrix::Zero();
  for (int i = 0; i < kStates; ++i) emit(i, layout_[0].x + i, 1.0);
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    if (!terminal) {
      if (x != nullptr) dynamics_->linearize(seg<kStates>(x, L.x), seg<kInputs>(x, L.u), d_, A, B);
      const int x_next = layout_[k + 1].x;
      for (int i = 0; i < kStates; ++i) {
        for (int j = 0; j < kStates; ++j)
          if (dynamics_entry(i, j)) emit(L.dyn + i, L.x + j, A(i, j));
        for (int j = 0; j < kInputs; ++j) emit(L.dyn + i, L.u + j, B(i, j));
        emit(L.dyn + i, x_next + i, -1.0);
      }
    }
    for (int i = 0; i < st.num_general(); ++i) {
      for (int j = 0; j < kStates; ++j)
        if (st.G(i, j) != 0.0) emit(L.gen + i, L.x + j, st.G(i, j));
      if (!terminal)
        for (int j = 0; j < kInputs; ++j)
          if (st.D(i, j) != 0.0) emit(L.gen + i, L.u + j, st.D(i, j));
      if (L.slack[i] >= 0) emit(L.gen + i, L.slack[i], -1.0);
    }
    if (!terminal)
      for (int i = 0; i < st.num_equality(); ++i)
        for (int j = 0; j < kInputs; ++j)
          if (st.E(i, j) != 0.0) emit(L.eq + i, L.u + j, st.E(i, j));
  }
  if (terminal_row_ >= 0) {
    // d/dx_N (x_N - c)'P(x_N - c) = 2 P (x_N - c): dense.
    const int xN = layout_[N].x;
    StateVector grad = StateVector::Zero();
    if (x != nullptr) grad = 2.0 * qp.terminal.P * (seg<kStates>(x, xN) - qp.terminal.center);
    for (int j = 0; j < kStates; ++j) emit(terminal_row_, xN + j, grad(j));
  }
}

template <typename Emit>
void NlpTnlp::for_each_hessian(const double* x, double obj_factor, const double* lambda,
                               Emit&& emit) const {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  const bool with_p = terminal_row_ >= 0;
  const double lambda_terminal = with_p && lambda != nullptr ? lambda[terminal_row_] : 0.0;
  constexpr int c0 = kCurvedStateBegin;
  CurvedHessian H = CurvedHessian::Zero();
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    // sum_i pi_k(i) phi_i'' at (x_k, u_k): the dynamics rows' share of the Hessian.
    if (!terminal && x != nullptr)
      weighted_dynamics_hessian(*dynamics_, seg<kStates>(x, L.x), seg<kInputs>(x, L.u), d_,
                                seg<kStates>(lambda, L.dyn), H);
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j <= i; ++j) {
        const bool in_p = terminal && with_p && qp.terminal.P(i, j) != 0.0;
        const bool curved = !terminal && j >= c0;  // then i >= c0 too
        if (st.Q(i, j) == 0.0 && !in_p && !curved) continue;
        double v = obj_factor * st.Q(i, j);
        if (in_p) v += 2.0 * lambda_terminal * qp.terminal.P(i, j);
        if (curved) v += H(i - c0, j - c0);
        emit(L.x + i, L.x + j, v);
      }
    if (!terminal)
      for (int i = 0; i < kInputs; ++i) {
        // u_k follows x_k: the (u_k, x_k) block is below the diagonal.
        for (int j = c0; j < kStates; ++j) emit(L.u + i, L.x + j, H(kCurvedStates + i, j - c0));
        for (int j = 0; j <= i; ++j)
          emit(L.u + i, L.u + j, obj_factor * st.R(i, j) + H(kCurvedStates + i, kCurvedStates + j));
      }
  }
}

bool NlpTnlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                           IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = nnz_jac_;
  nnz_h_lag = nnz_hess_;
  index_style = C_STYLE;
  return true;
}

bool NlpTnlp::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                              Number* g_u) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  assert(n == n_ && m == m_);
  for (int i = 0; i < kStates; ++i) g_l[i] = g_u[i] = qp.x0(i);
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    for (int i = 0; i < kStates; ++i) {
      // No state bounds at k = 0: x_0 is pinned by its equality rows.
      x_l[L.x + i] = k == 0 ? -kIpoptInf : ipopt_bound(st.x_lb(i));
      x_u[L.x + i] = k == 0 ? kIpoptInf : ipopt_bound(st.x_ub(i));
    }
    if (!terminal) {
      for (int i = 0; i < kInputs; ++i) {
        x_l[L.u + i] = ipopt_bound(st.u_lb(i));
        x_u[L.u + i] = ipopt_bound(st.u_ub(i));
      }
      for (int i = 0; i < kStates; ++i) g_l[L.dyn + i] = g_u[L.dyn + i] = 0.0;
      for (int i = 0; i < st.num_equality(); ++i) g_l[L.eq + i] = g_u[L.eq + i] = st.e(i);
    }
    for (int i = 0; i < st.num_general(); ++i) {
      g_l[L.gen + i] = -kIpoptInf;
      g_u[L.gen + i] = st.g(i);
      if (L.slack[i] >= 0) {
        x_l[L.slack[i]] = 0.0;
        x_u[L.slack[i]] = kIpoptInf;
      }
    }
  }
  if (terminal_row_ >= 0) {
    g_l[terminal_row_] = -kIpoptInf;
    g_u[terminal_row_] = qp.terminal.level;
  }
  return true;
}

bool NlpTnlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                 Number* z_U, Index m, bool init_lambda, Number* lambda) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  const OcpSolution* w = start_;
  if ((init_z || init_lambda) && !multipliers_) return false;  // only asked for warm starts
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    const bool rows_ok = w != nullptr && rows_match(*w, st, k);
    if (init_x) {
      // Without a start every state at x0 and the inputs at 0 (hover thrust); Ipopt pushes
      // them inside their bounds.
      for (int i = 0; i < kStates; ++i) x[L.x + i] = w ? w->x[k](i) : qp.x0(i);
      if (!terminal)
        for (int i = 0; i < kInputs; ++i) x[L.u + i] = w ? w->u[k](i) : 0.0;
      // A slack the start does not give: the row's violation at the start (0 if it holds).
      for (int i = 0; i < st.num_general(); ++i) {
        if (L.slack[i] < 0) continue;
        double s = 0.0;
        if (rows_ok && std::isfinite(w->s[k](i))) {
          s = w->s[k](i);
        } else {
          s = st.G.row(i).dot(seg<kStates>(x, L.x)) - st.g(i);
          if (!terminal) s += st.D.row(i).dot(seg<kInputs>(x, L.u));
        }
        x[L.slack[i]] = std::max(0.0, s);
      }
    }
    if (init_z) {
      for (int i = 0; i < kStates; ++i) {
        z_L[L.x + i] = k > 0 ? w->mu_x_lb[k](i) : 0.0;
        z_U[L.x + i] = k > 0 ? w->mu_x_ub[k](i) : 0.0;
      }
      if (!terminal)
        for (int i = 0; i < kInputs; ++i) {
          z_L[L.u + i] = w->mu_u_lb[k](i);
          z_U[L.u + i] = w->mu_u_ub[k](i);
        }
      for (int i = 0; i < st.num_general(); ++i)
        if (L.slack[i] >= 0) {
          z_L[L.slack[i]] = rows_ok ? w->mu_s[k](i) : 0.0;
          z_U[L.slack[i]] = 0.0;
        }
    }
    if (init_lambda) {
      const bool eq_ok = !terminal && w->nu[k].size() == st.num_equality();
      if (k == 0)
        for (int i = 0; i < kStates; ++i) lambda[i] = -w->lam0(i);
      if (!terminal) {
        for (int i = 0; i < kStates; ++i) lambda[L.dyn + i] = w->pi[k](i);
        for (int i = 0; i < st.num_equality(); ++i) lambda[L.eq + i] = eq_ok ? w->nu[k](i) : 0.0;
      }
      for (int i = 0; i < st.num_general(); ++i) lambda[L.gen + i] = rows_ok ? w->mu_g[k](i) : 0.0;
    }
  }
  if (init_lambda && terminal_row_ >= 0) lambda[terminal_row_] = w->mu_terminal;
  return true;
}

bool NlpTnlp::eval_f(Index n, const Number* x, bool new_x, Number& obj_value) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  double f = 0.0;
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const auto xk = seg<kStates>(x, L.x);
    f += 0.5 * xk.dot(st.Q * xk) + st.q.dot(xk);
    if (k < N) {
      const auto uk = seg<kInputs>(x, L.u);
      f += 0.5 * uk.dot(st.R * uk) + st.r.dot(uk);
    }
    for (int i = 0; i < st.num_general(); ++i)
      if (L.slack[i] >= 0) f += st.soft(i) * x[L.slack[i]];
  }
  obj_value = f;
  return true;
}

bool NlpTnlp::eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    Eigen::Map<StateVector> gx(grad_f + L.x);
    gx = st.Q * seg<kStates>(x, L.x) + st.q;
    if (k < N) {
      Eigen::Map<InputVector> gu(grad_f + L.u);
      gu = st.R * seg<kInputs>(x, L.u) + st.r;
    }
    for (int i = 0; i < st.num_general(); ++i)
      if (L.slack[i] >= 0) grad_f[L.slack[i]] = st.soft(i);
  }
  return true;
}

bool NlpTnlp::eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  Eigen::Map<StateVector> g_init(g);
  g_init = seg<kStates>(x, layout_[0].x);
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    const auto xk = seg<kStates>(x, L.x);
    if (!terminal) {
      const auto uk = seg<kInputs>(x, L.u);
      Eigen::Map<StateVector> g_dyn(g + L.dyn);
      g_dyn = dynamics_->step(xk, uk, d_) - seg<kStates>(x, layout_[k + 1].x);
      for (int i = 0; i < st.num_equality(); ++i) g[L.eq + i] = st.E.row(i).dot(uk);
    }
    for (int i = 0; i < st.num_general(); ++i) {
      double v = st.G.row(i).dot(xk);
      if (!terminal) v += st.D.row(i).dot(seg<kInputs>(x, L.u));
      if (L.slack[i] >= 0) v -= x[L.slack[i]];
      g[L.gen + i] = v;
    }
  }
  if (terminal_row_ >= 0) {
    const StateVector e = seg<kStates>(x, layout_[N].x) - qp.terminal.center;
    g[terminal_row_] = e.dot(qp.terminal.P * e);
  }
  return true;
}

bool NlpTnlp::eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac,
                         Index* iRow, Index* jCol, Number* values) {
  int idx = 0;
  if (values == nullptr) {
    for_each_jacobian(nullptr, [&](int r, int c, double) {
      iRow[idx] = r;
      jCol[idx] = c;
      ++idx;
    });
  } else {
    for_each_jacobian(x, [&](int, int, double v) { values[idx++] = v; });
  }
  assert(idx == nele_jac);
  return true;
}

bool NlpTnlp::eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
                     const Number* lambda, bool new_lambda, Index nele_hess, Index* iRow,
                     Index* jCol, Number* values) {
  int idx = 0;
  if (values == nullptr) {
    for_each_hessian(nullptr, 1.0, nullptr, [&](int r, int c, double) {
      iRow[idx] = r;
      jCol[idx] = c;
      ++idx;
    });
  } else {
    for_each_hessian(x, obj_factor, lambda, [&](int, int, double v) { values[idx++] = v; });
  }
  assert(idx == nele_hess);
  return true;
}

void NlpTnlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                const Number* z_L, const Number* z_U, Index m, const Number* g,
                                const Number* lambda, Number obj_value,
                                const Ipopt::IpoptData* ip_data,
                                Ipopt::IpoptCalculatedQuantities* ip_cq) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  OcpSolution& out = *out_;
  // Multipliers of infinite bounds are zero by convention (Ipopt's are zero too, but say so).
  auto bound_mult = [](double bound, double z) { return std::isfinite(bound) ? z : 0.0; };
  out.lam0 = -seg<kStates>(lambda, 0);
  for (int k = 0; k <= N; ++k) {
    const ocp::BasicStage<NX>& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    out.x[k] = seg<kStates>(x, L.x);
    for (int i = 0; i < kStates; ++i) {
      out.mu_x_lb[k](i) = k > 0 ? bound_mult(st.x_lb(i), z_L[L.x + i]) : 0.0;
      out.mu_x_ub[k](i) = k > 0 ? bound_mult(st.x_ub(i), z_U[L.x + i]) : 0.0;
    }
    if (!terminal) {
      out.u[k] = seg<kInputs>(x, L.u);
      out.pi[k] = seg<kStates>(lambda, L.dyn);
      for (int i = 0; i < kInputs; ++i) {
        out.mu_u_lb[k](i) = bound_mult(st.u_lb(i), z_L[L.u + i]);
        out.mu_u_ub[k](i) = bound_mult(st.u_ub(i), z_U[L.u + i]);
      }
      for (int i = 0; i < st.num_equality(); ++i) out.nu[k](i) = lambda[L.eq + i];
    }
    for (int i = 0; i < st.num_general(); ++i) {
      out.mu_g[k](i) = lambda[L.gen + i];
      const bool soft = L.slack[i] >= 0;
      out.s[k](i) = soft ? x[L.slack[i]] : 0.0;
      out.mu_s[k](i) = soft ? z_L[L.slack[i]] : 0.0;
    }
  }
  out.mu_terminal = terminal_row_ >= 0 ? lambda[terminal_row_] : 0.0;
  finalized_ = true;
}

}  // namespace quadmpc::solvers::internal
