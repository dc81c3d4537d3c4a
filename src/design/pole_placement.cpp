#include "quadmpc/design/pole_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "design/slicot.hpp"
#include "quadmpc/design/spectrum.hpp"

namespace quadmpc::design {

namespace {

/// The desired spectrum in SLICOT's layout: complex pairs consecutive, (re, +im), (re, -im).
struct SlicotSpectrum {
  Eigen::VectorXd wr, wi;
};

SlicotSpectrum to_slicot_spectrum(const std::vector<std::complex<double>>& desired,
                                  const char* who) {
  const int n = static_cast<int>(desired.size());
  std::vector<bool> used(n, false);
  std::vector<double> wr, wi;
  for (int i = 0; i < n; ++i) {
    const auto z = desired[i];
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag()))
      throw std::invalid_argument(std::string(who) + ": desired eigenvalue " + std::to_string(i) +
                                  " is not finite");
    if (z.imag() == 0.0) {
      used[i] = true;
      wr.push_back(z.real());
      wi.push_back(0.0);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (used[i] || desired[i].imag() < 0.0) continue;
    const auto z = desired[i];
    const double tol = 1e-12 * std::max(1.0, std::abs(z));
    int partner = -1;
    for (int j = 0; j < n && partner < 0; ++j)
      if (!used[j] && j != i && desired[j].imag() < 0.0 && std::abs(desired[j] - std::conj(z)) <= tol)
        partner = j;
    if (partner < 0) continue;  // reported below
    used[i] = used[partner] = true;
    wr.push_back(z.real());
    wi.push_back(z.imag());
    wr.push_back(z.real());
    wi.push_back(-z.imag());
  }
  for (int i = 0; i < n; ++i) {
    if (!used[i]) {
      std::ostringstream msg;
      msg << who << ": desired eigenvalue " << i << " = " << desired[i].real() << " + "
          << desired[i].imag() << "i has no complex-conjugate partner (a real gain needs a "
          << "spectrum closed under conjugation)";
      throw std::invalid_argument(msg.str());
    }
  }
  SlicotSpectrum s;
  s.wr = Eigen::Map<const Eigen::VectorXd>(wr.data(), n);
  s.wi = Eigen::Map<const Eigen::VectorXd>(wi.data(), n);
  return s;
}

/// Common core: SB01BD on (A, B), returning SLICOT's F (eig(A + B F) = desired).
struct Placement {
  Eigen::MatrixXd F_slicot;
  bool placed = false;
  std::string error, warning;
};

Placement place(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                const std::vector<std::complex<double>>& desired, const char* who,
                const char* uncontrollable_word) {
  const SlicotSpectrum spec = to_slicot_spectrum(desired, who);
  // ALPHA = 0: SB01BD leaves every eigenvalue of modulus < ALPHA where it is. The obvious
  // choice ALPHA = 1 ("leave the stable ones") would keep stable open-loop modes and place
  // fewer than n values. TOL <= 0: SLICOT's default n eps max(|A|_1, |B|_1) for deciding
  // that a block is uncontrollable.
  const internal::Sb01bdOutput out =
      internal::sb01bd_discrete(A, B, spec.wr, spec.wi, /*alpha=*/0.0, /*tol=*/0.0);
  Placement p;
  p.F_slicot = out.F;
  const int n = static_cast<int>(A.rows());
  std::ostringstream err;
  if (out.info != 0 && out.info != 3 && out.info != 4) {
    err << out.message;
  } else if (out.nup > 0) {
    err << "SB01BD found " << out.nup << " " << uncontrollable_word
        << " eigenvalue(s) that no gain can move; placed " << out.nap << " of " << n;
  } else if (out.nap != n) {
    err << "SB01BD placed only " << out.nap << " of " << n << " eigenvalues";
    if (!out.message.empty()) err << " (" << out.message << ")";
  } else if (!out.F.allFinite()) {
    err << "SB01BD returned a non-finite gain";
  }
  p.error = err.str();
  p.placed = p.error.empty();
  if (out.iwarn > 0)
    p.warning = "SB01BD: " + std::to_string(out.iwarn) +
                " assignment step(s) violated |F_i| <= 100 |A|/|B|; the gain may be large and "
                "the placement sensitive";
  return p;
}

void check_sizes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& X, bool x_is_output,
                 std::size_t n_desired, const char* who) {
  std::ostringstream why;
  const auto n = A.rows();
  if (n < 1 || A.cols() != n) {
    why << "A must be square and non-empty (got " << A.rows() << "x" << A.cols() << ")";
  } else if (x_is_output ? (X.cols() != n || X.rows() < 1) : (X.rows() != n || X.cols() < 1)) {
    why << (x_is_output ? "C must be px" : "B must be ") << n << (x_is_output ? "" : "xm")
        << " (got " << X.rows() << "x" << X.cols() << ")";
  } else if (static_cast<Eigen::Index>(n_desired) != n) {
    why << "need exactly " << n << " desired eigenvalues (got " << n_desired << ")";
  } else if (!A.allFinite() || !X.allFinite()) {
    why << "matrices must be finite";
  }
  if (!why.str().empty()) throw std::invalid_argument(std::string(who) + ": " + why.str());
}

/// Compares the achieved spectrum (already matched) with the desired one, cluster by
/// cluster of equal desired values; returns "" if acceptable, else why not.
std::string check_spectrum(const std::vector<std::complex<double>>& desired,
                           const std::vector<std::complex<double>>& achieved,
                           const Eigen::MatrixXd& A_cl, double tolerance, const char* what,
                           double* max_cluster_mean_error) {
  const std::size_t n = desired.size();
  const double eps_a = std::numeric_limits<double>::epsilon() * std::max(1.0, A_cl.norm());
  std::vector<bool> done(n, false);
  double worst_mean = 0.0;
  std::ostringstream why;
  for (std::size_t i = 0; i < n; ++i) {
    if (done[i]) continue;
    const double same = 1e-12 * std::max(1.0, std::abs(desired[i]));
    std::complex<double> sum = 0.0;
    double worst_single = 0.0;
    int k = 0;
    for (std::size_t j = i; j < n; ++j) {
      if (done[j] || std::abs(desired[j] - desired[i]) > same) continue;
      done[j] = true;
      sum += achieved[j];
      worst_single = std::max(worst_single, std::abs(achieved[j] - desired[i]));
      ++k;
    }
    const double mean_error = std::abs(sum / static_cast<double>(k) - desired[i]);
    worst_mean = std::max(worst_mean, mean_error);
    const double single_bound = std::max(tolerance, 100.0 * std::pow(eps_a, 1.0 / k));
    if (why.str().empty() && (!(mean_error <= tolerance) || !(worst_single <= single_bound))) {
      why << "achieved eigenvalues of " << what << " near " << desired[i].real() << " + "
          << desired[i].imag() << "i (multiplicity " << k << ") are off by up to "
          << worst_single << " (bound " << single_bound << "), their mean by " << mean_error
          << " (tolerance " << tolerance << ")";
    }
  }
  *max_cluster_mean_error = worst_mean;
  return why.str();
}

}  // namespace

double match_eigenvalues(const std::vector<std::complex<double>>& desired,
                         const std::vector<std::complex<double>>& computed,
                         std::vector<std::complex<double>>* matched) {
  const std::size_t n = desired.size();
  if (computed.size() != n)
    throw std::invalid_argument("match_eigenvalues: sizes differ");
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  pairs.reserve(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) pairs.emplace_back(std::abs(desired[i] - computed[j]), i, j);
  std::sort(pairs.begin(), pairs.end());  // ties broken by index: deterministic
  std::vector<bool> used_d(n, false), used_c(n, false);
  std::vector<std::complex<double>> result(n);
  double worst = 0.0;
  std::size_t paired = 0;
  for (const auto& [dist, i, j] : pairs) {
    if (used_d[i] || used_c[j]) continue;
    used_d[i] = used_c[j] = true;
    result[i] = computed[j];
    worst = std::max(worst, dist);
    if (++paired == n) break;
  }
  if (matched) *matched = std::move(result);
  return worst;
}

PlacementResult place_observer(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                               const std::vector<std::complex<double>>& desired,
                               double tolerance) {
  constexpr const char* kWho = "place_observer";
  check_sizes(A, C, /*x_is_output=*/true, desired.size(), kWho);
  // Duality: eig(A - L C) = eig(A' - C' L'). SB01BD gives F with eig(A' + C' F) = desired,
  // hence L = -F'.
  const Eigen::MatrixXd At = A.transpose(), Ct = C.transpose();
  const Placement p = place(At, Ct, desired, kWho, "unobservable");
  PlacementResult out;
  out.L = -p.F_slicot.transpose();
  out.warning = p.warning;
  out.max_eigenvalue_error =
      match_eigenvalues(desired, eigenvalues(A - out.L * C), &out.achieved);
  const std::string spectrum = check_spectrum(desired, out.achieved, A - out.L * C, tolerance,
                                              "A - L C", &out.max_cluster_mean_error);
  out.error = p.error.empty() ? spectrum : p.error;
  out.ok = out.error.empty();
  return out;
}

StateFeedbackResult place_state_feedback(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const std::vector<std::complex<double>>& desired,
                                         double tolerance) {
  constexpr const char* kWho = "place_state_feedback";
  check_sizes(A, B, /*x_is_output=*/false, desired.size(), kWho);
  const Placement p = place(A, B, desired, kWho, "uncontrollable");
  StateFeedbackResult out;
  out.F = -p.F_slicot;  // SLICOT: A + B F_slicot; here u = -F x
  out.warning = p.warning;
  out.max_eigenvalue_error =
      match_eigenvalues(desired, eigenvalues(A - B * out.F), &out.achieved);
  const std::string spectrum = check_spectrum(desired, out.achieved, A - B * out.F, tolerance,
                                              "A - B F", &out.max_cluster_mean_error);
  out.error = p.error.empty() ? spectrum : p.error;
  out.ok = out.error.empty();
  return out;
}

}  // namespace quadmpc::design
