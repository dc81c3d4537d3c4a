#include "solvers/ipopt_nlp_tnlp.hpp"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/AutoDiff>

#include "quadmpc/model/linear_model.hpp"

namespace quadmpc::solvers::internal {

namespace {

using State = model::NonlinearModel::State;

constexpr int NX = kFullStates;
constexpr const int (&kPlantOf)[NX] = model::ModelStates<NX>::plant_index;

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
  dynamics_ = &dynamics;
  d_ = d;
  if (start != nullptr && !primal_fits(*start, qp.horizon)) start = nullptr;
  lay_out(qp, start, start != nullptr && use_multipliers && multipliers_fit(*start, qp), out);
}

void NlpTnlp::dynamics_rows(const Stage& st, StateSeg xk, InputSeg uk, StateSeg x_next,
                            Eigen::Map<StateVector> g) const {
  g = dynamics_->step(xk, uk, d_) - x_next;
}

/// The attitude and rate columns, all of B, and the constant part d(p+, v+)/d(p, v) =
/// [I, dt I; 0, I] (NonlinearModel::linearize sets exactly these).
bool NlpTnlp::dynamics_entry(const Stage& st, int i, int j) const {
  return j >= kCurvedStateBegin || (i < kCurvedStateBegin && j == i) || (i < 3 && j == i + 3);
}

void NlpTnlp::dynamics_jacobian(const Stage& st, StateSeg xk, InputSeg uk, StateMatrix& A,
                                InputMatrix& B) const {
  dynamics_->linearize(xk, uk, d_, A, B);
}

void NlpTnlp::dynamics_hessian(StateSeg xk, InputSeg uk, StateSeg pi, StageHessian& H) const {
  CurvedHessian curved;
  weighted_dynamics_hessian(*dynamics_, xk, uk, d_, pi, curved);
  H.bottomRightCorner<kCurvedVariables, kCurvedVariables>() = curved;
}

double NlpTnlp::start_slack(int k, int i, const double* x) const {
  const Stage& st = qp_->stages[k];
  const StageLayout& L = layout_[k];
  if (start_ != nullptr && rows_match(*start_, st, k) && std::isfinite(start_->s[k](i)))
    return std::max(0.0, start_->s[k](i));
  double s = st.G.row(i).dot(seg<kStates>(x, L.x)) - st.g(i);
  if (k < qp_->horizon) s += st.D.row(i).dot(seg<kInputs>(x, L.u));
  return std::max(0.0, s);
}

}  // namespace quadmpc::solvers::internal
