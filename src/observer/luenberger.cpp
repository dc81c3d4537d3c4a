#include "quadmpc/observer/luenberger.hpp"

#include <Eigen/LU>

#include "quadmpc/design/pole_placement.hpp"
#include "quadmpc/design/rank.hpp"

namespace quadmpc::observer {

AugmentedModel augment(const model::DiscreteModel& m) {
  AugmentedModel a;
  a.A.setZero();
  a.A.topLeftCorner<kStates, kStates>() = m.A;
  a.A.topRightCorner<kStates, kDisturbances>() = m.Bd;
  a.A.bottomRightCorner<kDisturbances, kDisturbances>().setIdentity();
  a.B.setZero();
  a.B.topRows<kStates>() = m.B;
  a.C.setZero();
  a.C.leftCols<kStates>().setIdentity();
  return a;
}

ObserverDesign design_observer(const model::DiscreteModel& m,
                               const std::vector<std::complex<double>>& eigenvalues) {
  ObserverDesign d;
  const AugmentedModel a = augment(m);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(kStates, kStates);
  const Eigen::MatrixXd Cd = Eigen::MatrixXd::Zero(kStates, kDisturbances);
  d.observability_rank = design::observability_rank(m.A, C);
  d.hautus_rank = design::hautus_observability_rank(m.A, m.Bd, C, Cd);
  const design::PlacementResult p = design::place_observer(a.A, a.C, eigenvalues);
  d.ok = p.ok;
  d.error = p.error;
  d.achieved = p.achieved;
  d.max_eigenvalue_error = p.max_eigenvalue_error;
  if (p.ok) d.L = p.L;
  return d;
}

LuenbergerObserver::LuenbergerObserver(const AugmentedModel& model, const ObserverGainMatrix& L)
    : model_(model), Lf_(model.A.partialPivLu().solve(L)) {}

void LuenbergerObserver::reset(const StateVector& y0) {
  z_.head<kStates>() = y0;
  z_.tail<kDisturbances>().setZero();
}

void LuenbergerObserver::update(const InputVector& u_prev, const StateVector& y) {
  const AugmentedVector predicted = model_.A * z_ + model_.B * u_prev;
  z_ = predicted + Lf_ * (y - model_.C * predicted);
}

}  // namespace quadmpc::observer
