#include "quadmpc/observer/luenberger.hpp"

#include <algorithm>

#include <Eigen/LU>

#include "quadmpc/design/pole_placement.hpp"
#include "quadmpc/design/rank.hpp"
#include "quadmpc/design/spectrum.hpp"

namespace quadmpc::observer {

template <int NX>
BasicAugmentedModel<NX> augment(const model::BasicDiscreteModel<NX>& m) {
  QUADMPC_MODEL_TYPES(NX);
  BasicAugmentedModel<NX> a;
  a.A.setZero();
  a.A.template topLeftCorner<kStates, kStates>() = m.A;
  a.A.template topRightCorner<kStates, kDisturbances>() = m.Bd;
  a.A.template bottomRightCorner<kDisturbances, kDisturbances>().setIdentity();
  a.B.setZero();
  a.B.template topRows<kStates>() = m.B;
  a.C.setZero();
  a.C.template leftCols<kStates>().setIdentity();
  return a;
}

namespace {

/// The kDecoupled gain (see the header). Returns an error text, empty on success.
/// eig: the paper's 13 modes (the full model's psi and r take kYawObserverEigenvalues).
template <int NX>
std::string decoupled_gain(const model::BasicDiscreteModel<NX>& m, const std::vector<std::complex<double>>& eig,
                           ObserverGainMatrixN<NX>& L) {
  QUADMPC_MODEL_TYPES(NX);
  if (eig.size() != static_cast<std::size_t>(ModelTypes<kPaperStates>::kAugmented)) return "expected 13 eigenvalues";
  // Velocity rows of B_d must be diagonal: each wind axis drives its own velocity.
  const Matrix3 Bv = m.Bd.template block<3, 3>(state_index::kVx, 0);
  if ((Bv - Matrix3(Bv.diagonal().asDiagonal())).cwiseAbs().maxCoeff() > 1e-12 ||
      (Bv.diagonal().array().abs() < 1e-12).any())
    return "the decoupled design needs a diagonal velocity block of B_d";
  std::vector<std::pair<std::complex<double>, std::complex<double>>> pairs;
  std::vector<double> reals;
  for (std::size_t i = 0; i < eig.size(); ++i) {
    if (eig[i].imag() == 0.0) { reals.push_back(eig[i].real()); continue; }
    if (i + 1 >= eig.size() || eig[i + 1] != std::conj(eig[i])) return "a complex eigenvalue without its conjugate next to it";
    pairs.emplace_back(eig[i], eig[i + 1]);
    ++i;
  }
  if (pairs.size() > 3) return "the decoupled design takes at most 3 complex pairs (one per wind axis)";
  std::vector<double> by_modulus = reals;
  std::stable_sort(by_modulus.begin(), by_modulus.end(),
                   [](double x, double y) { return std::abs(x) > std::abs(y); });
  const std::size_t need = 2 * (3 - pairs.size());
  std::vector<double> chosen(by_modulus.begin(), by_modulus.begin() + static_cast<long>(need));
  if (need == 6) {
    pairs.emplace_back(chosen[0], chosen[2]);
    pairs.emplace_back(chosen[1], chosen[3]);
    pairs.emplace_back(chosen[4], chosen[5]);
  } else {
    for (std::size_t i = 0; i + 1 < need; i += 2) pairs.emplace_back(chosen[i], chosen[i + 1]);
  }
  // The remaining reals, in the order given, for the 7 other states.
  std::vector<double> rest = reals;
  for (double c : chosen) rest.erase(std::find(rest.begin(), rest.end(), c));
  StateVector lambda = StateVector::Zero();
  const int others[7] = {state_index::kX, state_index::kY, state_index::kZ, state_index::kPhi,
                         state_index::kTheta, state_index::kPhiDot, state_index::kThetaDot};
  for (int i = 0; i < 7; ++i) lambda(others[i]) = rest[static_cast<std::size_t>(i)];
  if constexpr (NX == kFullStates) {
    lambda(state_index::kPsi) = kYawObserverEigenvalues[0];
    lambda(state_index::kR) = kYawObserverEigenvalues[1];
  }
  Matrix3 G = Matrix3::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    const auto [m1, m2] = pairs[static_cast<std::size_t>(axis)];
    const double trace = (m1 + m2).real(), det = (m1 * m2).real();
    const double lambda_v = trace - 1.0;  // trace of [[lambda_v, b], [-g, 1]]
    lambda(state_index::kVx + axis) = lambda_v;
    G(axis, axis) = (det - lambda_v) / Bv(axis, axis);  // det = lambda_v + b g
  }
  L.template topRows<kStates>() = m.A - StateMatrix(lambda.asDiagonal());
  L.template bottomRows<kDisturbances>().setZero();
  L.template block<3, 3>(kStates, state_index::kVx) = G;
  return "";
}

}  // namespace

template <int NX>
BasicObserverDesign<NX> design_observer(const model::BasicDiscreteModel<NX>& m,
                                        const std::vector<std::complex<double>>& configured,
                                        ObserverDesignMethod method) {
  QUADMPC_MODEL_TYPES(NX);
  BasicObserverDesign<NX> d;
  const BasicAugmentedModel<NX> a = augment(m);
  const std::vector<std::complex<double>> eigenvalues = observer_eigenvalues<NX>(configured);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(kStates, kStates);
  const Eigen::MatrixXd Cd = Eigen::MatrixXd::Zero(kStates, kDisturbances);
  d.observability_rank = design::observability_rank(m.A, C);
  d.hautus_rank = design::hautus_observability_rank(m.A, m.Bd, C, Cd);
  if (method == ObserverDesignMethod::kDecoupled) {
    d.error = decoupled_gain(m, configured, d.L);
    if (!d.error.empty()) return d;
    const AugmentedMatrix closed = a.A - d.L * a.C;
    d.achieved = design::eigenvalues(closed);
    std::vector<std::complex<double>> matched;
    d.max_eigenvalue_error = design::match_eigenvalues(eigenvalues, d.achieved, &matched);
    d.achieved = matched;
    d.ok = d.max_eigenvalue_error <= design::kPlacementTolerance;
    if (!d.ok) d.error = "achieved eigenvalues off by " + std::to_string(d.max_eigenvalue_error);
    return d;
  }
  const design::PlacementResult p = design::place_observer(a.A, a.C, eigenvalues);
  d.ok = p.ok;
  d.error = p.error;
  d.achieved = p.achieved;
  d.max_eigenvalue_error = p.max_eigenvalue_error;
  if (p.ok) d.L = p.L;
  return d;
}

template <int NX>
BasicLuenbergerObserver<NX>::BasicLuenbergerObserver(const AugmentedModel& model, const ObserverGainMatrix& L)
    : model_(model), Lf_(model.A.partialPivLu().solve(L)) {}

template <int NX>
void BasicLuenbergerObserver<NX>::reset(const StateVector& y0) {
  z_.template head<kStates>() = y0;
  z_.template tail<kDisturbances>().setZero();
}

template <int NX>
void BasicLuenbergerObserver<NX>::update(const InputVector& u_prev, const StateVector& y) {
  const AugmentedVector predicted = model_.predict(z_, u_prev);
  z_ = predicted + Lf_ * (y - model_.C * predicted);
}

#define QUADMPC_OBSERVER_INSTANTIATE(NX)                                                        \
  template BasicAugmentedModel<NX> augment(const model::BasicDiscreteModel<NX>&);               \
  template BasicObserverDesign<NX> design_observer(const model::BasicDiscreteModel<NX>&,        \
                                                   const std::vector<std::complex<double>>&,    \
                                                   ObserverDesignMethod);                       \
  template class BasicLuenbergerObserver<NX>;
QUADMPC_OBSERVER_INSTANTIATE(kPaperStates)
QUADMPC_OBSERVER_INSTANTIATE(kFullStates)
#undef QUADMPC_OBSERVER_INSTANTIATE

}  // namespace quadmpc::observer
