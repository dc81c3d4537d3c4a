#include "quadmpc/target/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadmpc::target {

std::string_view to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved: return "solved";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration_limit";
    case QpStatus::kNumerical: return "numerical";
    case QpStatus::kInvalid: return "invalid";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStepFraction = 0.995;  // of the way to the boundary of the positive orthant

template <typename V>
double inf_norm(const V& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

// Largest alpha in (0, 1] with s + alpha ds >= 0 (only where active is true).
template <typename V, typename F>
double max_step(const V& s, const V& ds, const F& active, double alpha) {
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (active(i) && ds(i) < 0.0) alpha = std::min(alpha, -s(i) / ds(i));
  }
  return alpha;
}

}  // namespace

DenseQpSolver::DenseQpSolver(const DenseQpSettings& settings)
    : settings_(settings), lu_(kMaxKkt) {}

const DenseQpResult& DenseQpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                          const Eigen::Ref<const Eigen::VectorXd>& f,
                                          const Eigen::Ref<const Eigen::MatrixXd>& Aeq,
                                          const Eigen::Ref<const Eigen::VectorXd>& beq,
                                          const Eigen::Ref<const Eigen::VectorXd>& lb,
                                          const Eigen::Ref<const Eigen::VectorXd>& ub) {
  result_.status = QpStatus::kInvalid;
  result_.iterations = 0;
  result_.polished = false;
  const Eigen::Index n = H.rows(), m = Aeq.rows();
  const bool sizes_ok = n <= kQpMaxVariables && m <= kQpMaxEqualities && H.cols() == n &&
                        f.size() == n && (Aeq.cols() == n || m == 0) && beq.size() == m &&
                        lb.size() == n && ub.size() == n;
  if (!sizes_ok) {
    n_ = m_ = 0;
    result_.z.resize(0);
    result_.y.resize(0);
    result_.bound_multipliers.resize(0);
    return result_;
  }
  n_ = static_cast<int>(n);
  m_ = static_cast<int>(m);
  H_ = H;
  f_ = f;
  A_.resize(m, n);
  if (m > 0) A_ = Aeq;
  b_ = beq;
  lb_ = lb;
  ub_ = ub;
  result_.z.setZero(n);
  result_.y.setZero(m);
  result_.bound_multipliers.setZero(n);
  const bool finite_data = H_.allFinite() && f_.allFinite() && A_.allFinite() && b_.allFinite() &&
                           !lb_.hasNaN() && !ub_.hasNaN();
  if (!finite_data) return result_;

  has_lb_.resize(n);
  has_ub_.resize(n);
  fixed_.resize(n);
  num_bounds_ = 0;
  for (int i = 0; i < n_; ++i) {
    if (lb_(i) > ub_(i) || lb_(i) == kInf || ub_(i) == -kInf) {
      result_.status = QpStatus::kInfeasible;
      return result_;
    }
    const bool finite_both = std::isfinite(lb_(i)) && std::isfinite(ub_(i));
    fixed_(i) = finite_both && ub_(i) - lb_(i) <= 1e-13 * std::max(1.0, std::abs(lb_(i)));
    has_lb_(i) = !fixed_(i) && std::isfinite(lb_(i));
    has_ub_(i) = !fixed_(i) && std::isfinite(ub_(i));
    num_bounds_ += static_cast<int>(has_lb_(i)) + static_cast<int>(has_ub_(i));
  }

  result_.from_active_set = false;
  bool done = false;
  if (settings_.warm_active_set && prev_n_ == n_ && prev_m_ == m_) {
    Flags pinned = fixed_, at_upper = Flags::Constant(n_, false);
    bool usable = true;
    for (int i = 0; i < n_; ++i) {
      if (fixed_(i)) continue;
      if (prev_lower_(i) && has_lb_(i)) {
        pinned(i) = true;
      } else if (prev_upper_(i) && has_ub_(i)) {
        pinned(i) = true;
        at_upper(i) = true;
      } else if (prev_lower_(i) || prev_upper_(i)) {
        usable = false;  // that bound is gone
      }
    }
    if (usable && solve_active_set(pinned, at_upper)) {
      result_.status = QpStatus::kSolved;
      result_.from_active_set = true;
      done = true;
    }
  }
  if (!done) {
    run_interior_point();
    if (result_.status == QpStatus::kSolved && settings_.polish) polish();
  }
  compute_final_residuals();
  if (result_.status == QpStatus::kSolved) {
    // Remember the active set: variables at a bound with a multiplier of the right sign.
    prev_n_ = n_;
    prev_m_ = m_;
    prev_lower_ = Flags::Constant(n_, false);
    prev_upper_ = Flags::Constant(n_, false);
    for (int i = 0; i < n_; ++i) {
      if (fixed_(i)) continue;
      const double w = result_.bound_multipliers(i);
      prev_lower_(i) = has_lb_(i) && w > 0.0 && result_.z(i) == lb_(i);
      prev_upper_(i) = has_ub_(i) && w < 0.0 && result_.z(i) == ub_(i);
    }
  } else {
    prev_n_ = -1;
  }
  return result_;
}

bool DenseQpSolver::factorize(const QpVector& sigma, const Flags& pinned, double delta) {
  const int N = n_ + m_;
  K_.setZero(N, N);
  K_.topLeftCorner(n_, n_) = H_;
  for (int i = 0; i < n_; ++i) K_(i, i) += sigma(i) + delta;
  if (m_ > 0) {
    K_.block(n_, 0, m_, n_) = A_;
    K_.block(0, n_, n_, m_) = A_.transpose();
    for (int j = 0; j < m_; ++j) K_(n_ + j, n_ + j) = -delta;
  }
  for (int i = 0; i < n_; ++i) {
    if (!pinned(i)) continue;
    K_.row(i).setZero();
    K_.col(i).setZero();
    K_(i, i) = 1.0;
  }
  if (!K_.allFinite()) return false;
  delta_ = delta;
  pinned_ = pinned;
  // The loop's target problem keeps its matrix and active set from step to step (only the
  // right-hand side moves with the wind estimate): the same K, the same factors.
  if (factored_size_ == N && std::equal(K_.data(), K_.data() + N * N, factored_.data())) return true;
  lu_.compute(K_);
  factored_ = K_;
  factored_size_ = N;
  return true;
}

void DenseQpSolver::solve_kkt(const KktVector& rhs, KktVector& sol) {
  const int N = n_ + m_;
  sol = lu_.solve(rhs);
  // K_ holds the regularised matrix; the unregularised one is K_ - delta diag(I, -I) off the
  // pinned rows, so its residual is rhs - K_ sol + delta [sol_top; -sol_bottom].
  for (int k = 0; k < settings_.refinement_steps && delta_ > 0.0; ++k) {
    res_.noalias() = rhs;
    res_.noalias() -= K_ * sol;
    for (int i = 0; i < n_; ++i) {
      if (!pinned_(i)) res_(i) += delta_ * sol(i);
    }
    for (int j = n_; j < N; ++j) res_(j) -= delta_ * sol(j);
    corr_ = lu_.solve(res_);
    sol += corr_;
  }
}

void DenseQpSolver::run_interior_point() {
  const double tol = settings_.tolerance;
  const double b_norm = inf_norm(b_), f_norm = inf_norm(f_);
  const int N = n_ + m_;
  auto lower = [&](Eigen::Index i) { return has_lb_(i); };
  auto upper = [&](Eigen::Index i) { return has_ub_(i); };

  // Initial point: z = 0 pushed well inside the bounds, unit bound multipliers.
  z_.setZero(n_);
  wl_.setZero(n_);
  wu_.setZero(n_);
  for (int i = 0; i < n_; ++i) {
    if (fixed_(i)) {
      z_(i) = 0.5 * (lb_(i) + ub_(i));
    } else if (has_lb_(i) && has_ub_(i)) {
      const double margin = std::min(1.0, 0.25 * (ub_(i) - lb_(i)));
      z_(i) = std::clamp(0.0, lb_(i) + margin, ub_(i) - margin);
    } else if (has_lb_(i)) {
      z_(i) = std::max(0.0, lb_(i) + 1.0);
    } else if (has_ub_(i)) {
      z_(i) = std::min(0.0, ub_(i) - 1.0);
    }
    if (has_lb_(i)) wl_(i) = 1.0;
    if (has_ub_(i)) wu_(i) = 1.0;
  }
  y_.setZero(m_);
  sl_.setZero(n_);
  su_.setZero(n_);
  sigma_.setZero(n_);
  rd_.setZero(n_);
  dz_.setZero(n_);
  dwl_.setZero(n_);
  dwu_.setZero(n_);
  tmp_.setZero(n_);
  rp_.setZero(m_);
  dy_.setZero(m_);
  rhs_.setZero(N);
  sol_.setZero(N);
  res_.setZero(N);
  corr_.setZero(N);

  for (int iter = 0; iter <= settings_.max_iterations; ++iter) {
    result_.iterations = iter;
    for (int i = 0; i < n_; ++i) {
      sl_(i) = has_lb_(i) ? z_(i) - lb_(i) : 0.0;
      su_(i) = has_ub_(i) ? ub_(i) - z_(i) : 0.0;
    }
    // Residuals: rd = Hz + f - A'y - wl + wu (absorbed by the free multiplier of a fixed
    // variable), rp = Az - b, mu = mean complementarity.
    rd_.noalias() = H_ * z_;
    rd_ += f_;
    if (m_ > 0) rd_.noalias() -= A_.transpose() * y_;
    rd_ -= wl_;
    rd_ += wu_;
    for (int i = 0; i < n_; ++i) {
      if (fixed_(i)) rd_(i) = 0.0;
    }
    rp_.noalias() = A_ * z_;
    rp_ -= b_;
    const double mu =
        num_bounds_ > 0 ? (sl_.dot(wl_) + su_.dot(wu_)) / static_cast<double>(num_bounds_) : 0.0;
    if (!z_.allFinite() || !y_.allFinite() || !std::isfinite(mu)) {
      result_.status = QpStatus::kNumerical;
      break;
    }
    tmp_.noalias() = H_ * z_;
    const double rp_scale = 1.0 + std::max(b_norm, inf_norm(A_ * z_));
    const double rd_scale = 1.0 + std::max({f_norm, inf_norm(tmp_), inf_norm(wl_), inf_norm(wu_)});
    if (inf_norm(rp_) <= tol * rp_scale && inf_norm(rd_) <= tol * rd_scale && mu <= tol) {
      result_.status = QpStatus::kSolved;
      break;
    }
    // Farkas certificate from the normalised duals: A'y + wl - wu ~ 0 (fixed variables absorb
    // their component) with b'y + lb'wl - ub'wu > 0 proves {Az = b, lb <= z <= ub} empty.
    const double dual_norm = std::max({inf_norm(y_), inf_norm(wl_), inf_norm(wu_)});
    if (iter > 0 && dual_norm > 1.0) {
      tmp_.setZero(n_);
      if (m_ > 0) tmp_.noalias() = A_.transpose() * y_;
      double value = b_.dot(y_);
      double residual = 0.0;
      for (int i = 0; i < n_; ++i) {
        if (fixed_(i)) {
          value -= lb_(i) * tmp_(i);
          continue;
        }
        if (has_lb_(i)) value += lb_(i) * wl_(i);
        if (has_ub_(i)) value -= ub_(i) * wu_(i);
        residual = std::max(residual, std::abs(tmp_(i) + wl_(i) - wu_(i)));
      }
      value /= dual_norm;
      residual /= dual_norm;
      if (value > settings_.infeasibility_tolerance &&
          residual * (1.0 + inf_norm(z_)) <= settings_.infeasibility_tolerance * value) {
        result_.status = QpStatus::kInfeasible;
        break;
      }
    }
    if (iter == settings_.max_iterations) {
      result_.status = QpStatus::kIterationLimit;
      break;
    }

    for (int i = 0; i < n_; ++i) {
      sigma_(i) = (has_lb_(i) ? wl_(i) / sl_(i) : 0.0) + (has_ub_(i) ? wu_(i) / su_(i) : 0.0);
    }
    if (!factorize(sigma_, fixed_, settings_.regularization)) {
      result_.status = QpStatus::kNumerical;
      break;
    }

    // Newton direction for complementarity targets rl (lower), ru (upper); see DenseQpSolver.
    //   (H + Sigma) dz - A'dy = -rd - rl/sl + ru/su,  A dz = -rp,
    //   dwl = (-rl - wl dz)/sl,  dwu = (-ru + wu dz)/su.
    auto direction = [&](const auto& rl_over_sl, const auto& ru_over_su) {
      for (int i = 0; i < n_; ++i) {
        rhs_(i) = fixed_(i) ? 0.0 : -rd_(i) - rl_over_sl(i) + ru_over_su(i);
      }
      for (int j = 0; j < m_; ++j) rhs_(n_ + j) = -rp_(j);
      solve_kkt(rhs_, sol_);
      dz_ = sol_.head(n_);
      dy_ = -sol_.tail(m_);
      for (int i = 0; i < n_; ++i) {
        dwl_(i) = has_lb_(i) ? -rl_over_sl(i) - wl_(i) / sl_(i) * dz_(i) : 0.0;
        dwu_(i) = has_ub_(i) ? -ru_over_su(i) + wu_(i) / su_(i) * dz_(i) : 0.0;
      }
    };
    auto step_to_boundary = [&]() {
      double alpha = kInf;
      alpha = max_step(sl_, dz_, lower, alpha);
      alpha = max_step(wl_, dwl_, lower, alpha);
      for (int i = 0; i < n_; ++i) {
        if (has_ub_(i) && dz_(i) > 0.0) alpha = std::min(alpha, su_(i) / dz_(i));
      }
      alpha = max_step(wu_, dwu_, upper, alpha);
      return alpha;
    };

    // Predictor (affine scaling): rl = sl wl, so rl/sl = wl.
    direction([&](int i) { return has_lb_(i) ? wl_(i) : 0.0; },
              [&](int i) { return has_ub_(i) ? wu_(i) : 0.0; });
    double sigma_centering = 0.0;
    if (num_bounds_ > 0) {
      const double alpha_aff = std::min(1.0, step_to_boundary());
      double mu_aff = 0.0;
      for (int i = 0; i < n_; ++i) {
        if (has_lb_(i)) mu_aff += (sl_(i) + alpha_aff * dz_(i)) * (wl_(i) + alpha_aff * dwl_(i));
        if (has_ub_(i)) mu_aff += (su_(i) - alpha_aff * dz_(i)) * (wu_(i) + alpha_aff * dwu_(i));
      }
      mu_aff /= static_cast<double>(num_bounds_);
      sigma_centering = std::clamp(mu_aff / mu, 0.0, 1.0);
      sigma_centering = sigma_centering * sigma_centering * sigma_centering;
      // Corrector: rl = sl wl + dsl_aff dwl_aff - sigma mu (dsl = dz, dsu = -dz).
      tmp_ = dz_;  // affine dz
      QpVector& dwl_aff = sigma_;  // sigma_ is no longer needed this iteration
      dwl_aff = dwl_;
      QpVector dwu_aff = dwu_;  // fixed-capacity: no allocation
      const double target = sigma_centering * mu;
      direction(
          [&](int i) {
            return has_lb_(i) ? wl_(i) + (tmp_(i) * dwl_aff(i) - target) / sl_(i) : 0.0;
          },
          [&](int i) {
            return has_ub_(i) ? wu_(i) + (-tmp_(i) * dwu_aff(i) - target) / su_(i) : 0.0;
          });
    }
    const double alpha = std::min(1.0, kStepFraction * step_to_boundary());
    z_ += alpha * dz_;
    y_ += alpha * dy_;
    wl_ += alpha * dwl_;
    wu_ += alpha * dwu_;
    if (alpha < 1e-14) {
      result_.status = QpStatus::kNumerical;  // stalled
      break;
    }
  }
  result_.z = z_;
  result_.y = y_;
  result_.bound_multipliers = wl_ - wu_;
  // A fixed variable's multiplier is whatever closes its row of the stationarity equation.
  tmp_.noalias() = H_ * z_;
  tmp_ += f_;
  if (m_ > 0) tmp_.noalias() -= A_.transpose() * y_;
  for (int i = 0; i < n_; ++i) {
    if (fixed_(i)) result_.bound_multipliers(i) = tmp_(i);
  }
}

void DenseQpSolver::polish() {
  // Active set from the interior-point solution: a bound is active where its multiplier
  // exceeds its slack. Pin those variables at the bound and solve the equality-constrained
  // KKT system of the rest exactly.
  Flags pinned = fixed_;
  Flags at_upper = Flags::Constant(n_, false);
  for (int i = 0; i < n_; ++i) {
    if (fixed_(i)) continue;
    if (has_lb_(i) && wl_(i) > z_(i) - lb_(i)) {
      pinned(i) = true;
    } else if (has_ub_(i) && wu_(i) > ub_(i) - z_(i)) {
      pinned(i) = true;
      at_upper(i) = true;
    }
  }
  if (solve_active_set(pinned, at_upper)) result_.polished = true;
}

bool DenseQpSolver::solve_active_set(const Flags& pinned, const Flags& at_upper) {
  QpVector z = QpVector::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    if (fixed_(i)) z(i) = 0.5 * (lb_(i) + ub_(i));
    else if (pinned(i)) z(i) = at_upper(i) ? ub_(i) : lb_(i);
  }
  QpVector zero_sigma = QpVector::Zero(n_);
  if (!factorize(zero_sigma, pinned, settings_.regularization)) return false;
  // Right-hand side with the pinned columns moved over.
  tmp_.setZero(n_);
  for (int i = 0; i < n_; ++i) {
    if (pinned(i)) tmp_(i) = z(i);
  }
  const int N = n_ + m_;
  rhs_.resize(N);
  rhs_.head(n_).noalias() = -f_;
  rhs_.head(n_).noalias() -= H_ * tmp_;
  for (int i = 0; i < n_; ++i) {
    if (pinned(i)) rhs_(i) = z(i);
  }
  if (m_ > 0) {
    rhs_.tail(m_) = b_;
    rhs_.tail(m_).noalias() -= A_ * tmp_;
  }
  solve_kkt(rhs_, sol_);
  if (!sol_.allFinite()) return false;
  QpVector zp = sol_.head(n_);
  for (int i = 0; i < n_; ++i) {
    if (pinned(i)) zp(i) = z(i);  // exactly at the bound
  }
  QpEqualityVector yp = -sol_.tail(m_);
  QpVector zeta = H_ * zp;
  zeta += f_;
  if (m_ > 0) zeta.noalias() -= A_.transpose() * yp;

  // Accept only a KKT point within the tolerance: primal feasible, stationary off the pinned
  // variables, multipliers of the right sign on them (then it is an optimum of the convex QP).
  const double tol = settings_.tolerance;
  const double scale = 1.0 + std::max({inf_norm(f_), inf_norm(b_), inf_norm(zeta), inf_norm(yp)});
  double worst = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (has_lb_(i)) worst = std::max(worst, lb_(i) - zp(i));
    if (has_ub_(i)) worst = std::max(worst, zp(i) - ub_(i));
    if (fixed_(i)) continue;
    if (!pinned(i)) worst = std::max(worst, std::abs(zeta(i)));
    else if (at_upper(i)) worst = std::max(worst, zeta(i));
    else worst = std::max(worst, -zeta(i));
  }
  if (m_ > 0) worst = std::max(worst, inf_norm(A_ * zp - b_));
  if (!(worst <= tol * scale)) return false;
  for (int i = 0; i < n_; ++i) {
    if (!pinned(i)) zeta(i) = 0.0;  // stationarity holds there to rounding
  }
  result_.z = zp;
  result_.y = yp;
  result_.bound_multipliers = zeta;
  return true;
}

void DenseQpSolver::compute_final_residuals() {
  const QpVector& z = result_.z;
  tmp_.noalias() = H_ * z;
  result_.objective = 0.5 * z.dot(tmp_) + f_.dot(z);
  tmp_ += f_;
  if (m_ > 0) tmp_.noalias() -= A_.transpose() * result_.y;
  tmp_ -= result_.bound_multipliers;
  result_.dual_residual = inf_norm(tmp_);
  double primal = m_ > 0 ? inf_norm(A_ * z - b_) : 0.0;
  double comp = 0.0;
  for (int i = 0; i < n_; ++i) {
    primal = std::max({primal, lb_(i) - z(i), z(i) - ub_(i)});
    const double w = result_.bound_multipliers(i);
    if (fixed_(i)) continue;
    if (w > 0.0) comp = std::max(comp, w * (std::isfinite(lb_(i)) ? z(i) - lb_(i) : kInf));
    if (w < 0.0) comp = std::max(comp, -w * (std::isfinite(ub_(i)) ? ub_(i) - z(i) : kInf));
  }
  result_.primal_residual = primal;
  result_.complementarity = comp;
}

}  // namespace quadmpc::target
