#pragma once
// Simple bounds of the riccati IPM (x and u lower and upper bounds): one block's data, iterate,
// residual and Newton terms side by side, since every elementwise kernel below touches them
// together.
#include <algorithm>
#include <cmath>

#include "solvers/riccati/kernels.hpp"

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

/// A set of simple bounds sgn * (z - bound) <= 0 written as sgn * (z - bound) + t = 0, t >= 0,
/// with multiplier lam >= 0. Infinite bounds are masked out (mask 0, t 1, lam 0, bound 0).
template <int n>
struct BoundBlock {
  using Vec = Eigen::Matrix<double, n, 1>;
  Vec bound, mask, t, lam;  // data and iterate
  Vec r;                    // primal residual sgn * (z - bound) + t
  Vec beta, dt, dlam;       // Newton: dlam = (lam / t) * sgn * dz + beta
  Vec corr;                 // Mehrotra second-order term dt_aff * dlam_aff
  Vec w;                    // barrier weight mask * lam / t (set by factorize)
};

/// Masks and bounds of a block from the data (enabled false: the block does not exist).
template <int n>
void load_bounds(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& bound, bool enabled) {
  for (int i = 0; i < n; ++i) {
    const bool finite = enabled && std::isfinite(bound(i));
    blk.mask(i) = finite ? 1.0 : 0.0;
    blk.bound(i) = finite ? bound(i) : 0.0;
  }
  // beta, dt, dlam and w are assigned in full (build_rhs, recover_inequalities, factorize)
  // before anything reads them; r is not assigned for the blocks that do not exist (x at
  // k = 0, u at k = N) and stays zero there.
  blk.t.setOnes();
  blk.lam.setZero();
  blk.r.setZero();
  blk.corr.setZero();
}

/// Slack and multiplier from the current z: t = max(-sgn (z - bound), floor), lam = mu / t.
/// With a dual warm start lam_ws (may be null), lam = max(lam_ws, mu / t).
template <int n>
void init_bounds(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& z, double sgn,
                 double floor, double mu, const Eigen::Matrix<double, n, 1>* lam_ws) {
  for (int i = 0; i < n; ++i) {
    if (blk.mask(i) == 0.0) continue;
    blk.t(i) = std::max(-sgn * (z(i) - blk.bound(i)), floor);
    blk.lam(i) = mu / blk.t(i);
    if (lam_ws != nullptr && std::isfinite((*lam_ws)(i))) blk.lam(i) = std::max(blk.lam(i), (*lam_ws)(i));
  }
}

/// Primal residual r = mask * (sgn * (z - bound) + t).
template <int n>
void bound_residual(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& z, double sgn) {
  blk.r = blk.mask.cwiseProduct(sgn * (z - blk.bound) + blk.t);
}

/// Sum of the products t * lam over the finite bounds.
template <int n>
double bound_complementarity_sum(const BoundBlock<n>& blk) {
  return blk.mask.cwiseProduct(blk.t).cwiseProduct(blk.lam).sum();
}

/// Largest product t * lam over the finite bounds.
template <int n>
double bound_complementarity_max(const BoundBlock<n>& blk) {
  return blk.mask.cwiseProduct(blk.t).cwiseProduct(blk.lam).maxCoeff();
}

/// The block's barrier weights, kept in blk.w for the products that follow.
template <int n>
const Eigen::Matrix<double, n, 1>& set_bound_weight(BoundBlock<n>& blk) {
  blk.w = blk.mask.cwiseProduct(blk.lam.cwiseQuotient(blk.t));
  return blk.w;
}

/// beta = mask * (lam * r - r_c) / t with r_c = lam * t + corr - sigma mu.
template <int n>
void bound_beta(BoundBlock<n>& blk, double sigma_mu) {
  const auto rc = blk.lam.cwiseProduct(blk.t) + blk.corr - Eigen::Matrix<double, n, 1>::Constant(sigma_mu);
  blk.beta = blk.mask.cwiseProduct((blk.lam.cwiseProduct(blk.r) - rc).cwiseQuotient(blk.t));
}

/// dt and dlam of sgn * (z - bound) + t = 0 for the primal direction dz.
template <int n>
void bound_recover(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& dz, double sgn) {
  const Eigen::Matrix<double, n, 1> a = sgn * dz;
  blk.dt = blk.mask.cwiseProduct(-blk.r - a);
  blk.dlam = blk.w.cwiseProduct(a) + blk.beta;
}

/// Largest alpha <= cap keeping the block's slacks and multipliers nonnegative.
template <int n>
double bound_step(const BoundBlock<n>& blk, double cap) {
  cap = step_to_boundary(blk.t, blk.dt, cap);
  return step_to_boundary(blk.lam, blk.dlam, cap);
}

/// Mehrotra's second-order term dt * dlam of the affine step.
template <int n>
void bound_store_corrector(BoundBlock<n>& blk) {
  blk.corr = blk.dt.cwiseProduct(blk.dlam);
}

/// Takes the step alpha on the slacks and multipliers.
template <int n>
void bound_step_take(BoundBlock<n>& blk, double alpha) {
  blk.t += alpha * blk.dt;
  blk.lam += alpha * blk.dlam;
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
