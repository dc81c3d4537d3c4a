#include "solvers/ipopt_tnlp.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace quadmpc::solvers::internal {

namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kIpoptInf = 1e20;  // >= nlp_{lower,upper}_bound_inf (1e19): no bound

double ipopt_bound(double b) {
  if (b == ocp::kInf) return kIpoptInf;
  if (b == -ocp::kInf) return -kIpoptInf;
  return b;
}

}  // namespace

template <int NX>
void OcpTnlp<NX>::set_problem(const OcpQp& qp, const OcpSolution* warm, OcpSolution& out) {
  const int N = qp.horizon;
  // A warm start of another horizon is useless: drop it (stage row counts are checked later).
  const bool fits =
      warm != nullptr && static_cast<int>(warm->x.size()) == N + 1 &&
      static_cast<int>(warm->u.size()) == N && static_cast<int>(warm->pi.size()) == N &&
      static_cast<int>(warm->nu.size()) == N && static_cast<int>(warm->s.size()) == N + 1 &&
      static_cast<int>(warm->mu_g.size()) == N + 1 &&
      static_cast<int>(warm->mu_s.size()) == N + 1 &&
      static_cast<int>(warm->mu_x_lb.size()) == N + 1 &&
      static_cast<int>(warm->mu_x_ub.size()) == N + 1 &&
      static_cast<int>(warm->mu_u_lb.size()) == N && static_cast<int>(warm->mu_u_ub.size()) == N;
  lay_out(qp, fits ? warm : nullptr, fits, out);
}

template <int NX>
void OcpTnlp<NX>::lay_out(const OcpQp& qp, const OcpSolution* start, bool multipliers,
                          OcpSolution& out) {
  const int N = qp.horizon;
  qp_ = &qp;
  out_ = &out;
  finalized_ = false;
  start_ = start;
  multipliers_ = multipliers;
  layout_.resize(N + 1);
  int var = 0;
  int row = kStates;  // rows 0..nx-1: x_0 = x0
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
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

template <int NX>
void OcpTnlp<NX>::dynamics_rows(const Stage& st, StateSeg xk, InputSeg uk, StateSeg x_next,
                                Eigen::Map<StateVector> g) const {
  g = st.A * xk + st.B * uk - x_next;
}

template <int NX>
bool OcpTnlp<NX>::dynamics_entry(const Stage& st, int i, int j) const {
  return j < kStates ? st.A(i, j) != 0.0 : st.B(i, j - kStates) != 0.0;
}

template <int NX>
void OcpTnlp<NX>::dynamics_jacobian(const Stage& st, StateSeg xk, InputSeg uk, StateMatrix& A,
                                    InputMatrix& B) const {
  A = st.A;
  B = st.B;
}

template <int NX>
double OcpTnlp<NX>::start_slack(int k, int i, const double* x) const {
  return start_ != nullptr && rows_match(*start_, qp_->stages[k], k)
             ? std::max(0.0, start_->s[k](i))
             : 0.0;
}

template <int NX>
template <typename Emit>
void OcpTnlp<NX>::for_each_jacobian(const double* x, Emit&& emit) const {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  StateMatrix A = StateMatrix::Zero();
  InputMatrix B = InputMatrix::Zero();
  for (int i = 0; i < kStates; ++i) emit(i, layout_[0].x + i, 1.0);
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    if (!terminal) {
      if (x != nullptr) dynamics_jacobian(st, seg<kStates>(x, L.x), seg<kInputs>(x, L.u), A, B);
      const int x_next = layout_[k + 1].x;
      for (int i = 0; i < kStates; ++i) {
        for (int j = 0; j < kStates; ++j)
          if (dynamics_entry(st, i, j)) emit(L.dyn + i, L.x + j, A(i, j));
        for (int j = 0; j < kInputs; ++j)
          if (dynamics_entry(st, i, kStates + j)) emit(L.dyn + i, L.u + j, B(i, j));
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

template <int NX>
template <typename Emit>
void OcpTnlp<NX>::for_each_hessian(const double* x, double obj_factor, const double* lambda,
                                   Emit&& emit) const {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  const bool with_p = terminal_row_ >= 0;
  const double lambda_terminal = with_p && lambda != nullptr ? lambda[terminal_row_] : 0.0;
  const int c0 = curved_begin();
  StageHessian H = StageHessian::Zero();
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    // Whether z_k(i), z_k(j) get the dynamics rows' share of the Hessian (H), and H itself.
    const auto curved = [&](int i, int j) { return !terminal && i >= c0 && j >= c0; };
    if (!terminal && x != nullptr)
      dynamics_hessian(seg<kStates>(x, L.x), seg<kInputs>(x, L.u), seg<kStates>(lambda, L.dyn), H);
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j <= i; ++j) {
        const bool in_p = terminal && with_p && qp.terminal.P(i, j) != 0.0;
        if (st.Q(i, j) == 0.0 && !in_p && !curved(i, j)) continue;
        double v = obj_factor * st.Q(i, j);
        if (in_p) v += 2.0 * lambda_terminal * qp.terminal.P(i, j);
        if (curved(i, j)) v += H(i, j);
        emit(L.x + i, L.x + j, v);
      }
    if (!terminal)
      for (int i = 0; i < kInputs; ++i) {
        // u_k follows x_k: the (u_k, x_k) block is below the diagonal.
        const int zi = kStates + i;
        for (int j = 0; j < kStates; ++j)
          if (curved(zi, j)) emit(L.u + i, L.x + j, H(zi, j));
        for (int j = 0; j <= i; ++j) {
          const int zj = kStates + j;
          if (st.R(i, j) == 0.0 && !curved(zi, zj)) continue;
          double v = obj_factor * st.R(i, j);
          if (curved(zi, zj)) v += H(zi, zj);
          emit(L.u + i, L.u + j, v);
        }
      }
  }
}

template <int NX>
bool OcpTnlp<NX>::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                           IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = nnz_jac_;
  nnz_h_lag = nnz_hess_;
  index_style = C_STYLE;
  return true;
}

template <int NX>
bool OcpTnlp<NX>::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                              Number* g_u) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  assert(n == n_ && m == m_);
  for (int i = 0; i < kStates; ++i) g_l[i] = g_u[i] = qp.x0(i);
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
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
      const StateVector rhs = dynamics_rhs(st);
      for (int i = 0; i < kStates; ++i) g_l[L.dyn + i] = g_u[L.dyn + i] = rhs(i);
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

template <int NX>
bool OcpTnlp<NX>::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                 Number* z_U, Index m, bool init_lambda, Number* lambda) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  const OcpSolution* w = start_;
  if ((init_z || init_lambda) && !multipliers_) return false;  // only asked for warm starts
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    const bool rows_ok = w != nullptr && rows_match(*w, st, k);
    const bool eq_ok = w != nullptr && !terminal && w->nu[k].size() == st.num_equality();
    if (init_x) {
      // Without a start every state at x0, the inputs at 0 (Ipopt pushes them inside their
      // bounds).
      for (int i = 0; i < kStates; ++i) x[L.x + i] = w ? w->x[k](i) : qp.x0(i);
      if (!terminal)
        for (int i = 0; i < kInputs; ++i) x[L.u + i] = w ? w->u[k](i) : 0.0;
      for (int i = 0; i < st.num_general(); ++i)
        if (L.slack[i] >= 0) x[L.slack[i]] = start_slack(k, i, x);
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
      if (k == 0)
        for (int i = 0; i < kStates; ++i) lambda[i] = -w->lam0(i);
      if (!terminal) {
        for (int i = 0; i < kStates; ++i) lambda[L.dyn + i] = w->pi[k](i);
        for (int i = 0; i < st.num_equality(); ++i) lambda[L.eq + i] = eq_ok ? w->nu[k](i) : 0.0;
      }
      for (int i = 0; i < st.num_general(); ++i)
        lambda[L.gen + i] = rows_ok ? w->mu_g[k](i) : 0.0;
    }
  }
  if (init_lambda && terminal_row_ >= 0) lambda[terminal_row_] = w->mu_terminal;
  return true;
}

template <int NX>
bool OcpTnlp<NX>::eval_f(Index n, const Number* x, bool new_x, Number& obj_value) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  double f = 0.0;
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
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

template <int NX>
bool OcpTnlp<NX>::eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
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

template <int NX>
bool OcpTnlp<NX>::eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) {
  const OcpQp& qp = *qp_;
  const int N = qp.horizon;
  Eigen::Map<StateVector> g_init(g);
  g_init = seg<kStates>(x, layout_[0].x);
  for (int k = 0; k <= N; ++k) {
    const Stage& st = qp.stages[k];
    const StageLayout& L = layout_[k];
    const bool terminal = (k == N);
    const auto xk = seg<kStates>(x, L.x);
    if (!terminal) {
      const auto uk = seg<kInputs>(x, L.u);
      dynamics_rows(st, xk, uk, seg<kStates>(x, layout_[k + 1].x), Eigen::Map<StateVector>(g + L.dyn));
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

template <int NX>
bool OcpTnlp<NX>::eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac,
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

template <int NX>
bool OcpTnlp<NX>::eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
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

template <int NX>
void OcpTnlp<NX>::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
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
    const Stage& st = qp.stages[k];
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

template class OcpTnlp<kPaperStates>;
template class OcpTnlp<kFullStates>;

}  // namespace quadmpc::solvers::internal
