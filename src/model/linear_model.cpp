#include "quadmpc/model/linear_model.hpp"

#include <unsupported/Eigen/AutoDiff>
#include <unsupported/Eigen/MatrixFunctions>

namespace quadmpc::model {

namespace {
constexpr int kVars = kPlantStates + kInputs;  // differentiate w.r.t. [x; F]
using Derivative = Eigen::Matrix<double, kVars, 1>;
using AD = Eigen::AutoDiffScalar<Derivative>;
}  // namespace

PlantJacobians plant_jacobians(const plant::QuadrotorParams& prm, const PlantState& x,
                               const InputVector& F, const Vector3& a_wind) {
  Eigen::Matrix<AD, kPlantStates, 1> xa;
  Eigen::Matrix<AD, kInputs, 1> Fa;
  Eigen::Matrix<AD, 3, 1> wa;
  for (int i = 0; i < kPlantStates; ++i) xa(i) = AD(x(i), kVars, i);
  for (int i = 0; i < kInputs; ++i) Fa(i) = AD(F(i), kVars, kPlantStates + i);
  for (int i = 0; i < 3; ++i) wa(i) = AD(a_wind(i), Derivative::Zero());
  const Eigen::Matrix<AD, kPlantStates, 1> f = plant::dynamics<AD>(prm, xa, Fa, wa);
  PlantJacobians J;
  for (int i = 0; i < kPlantStates; ++i) {
    J.A.row(i) = f(i).derivatives().head<kPlantStates>().transpose();
    J.B.row(i) = f(i).derivatives().tail<kInputs>().transpose();
  }
  return J;
}

namespace {

/// The Jacobians at hover with yaw `yaw`, reduced to the NX model states.
template <int NX>
BasicContinuousModel<NX> reduce_at_hover(const plant::QuadrotorParams& prm, double yaw) {
  PlantState x = PlantState::Zero();
  x(plant_index::kPsi) = yaw;
  const InputVector F = InputVector::Constant(prm.hover_force());
  const PlantJacobians J = plant_jacobians(prm, x, F, Vector3::Zero());
  constexpr const int (&index)[NX] = ModelStates<NX>::plant_index;
  BasicContinuousModel<NX> c;
  for (int i = 0; i < NX; ++i) {
    for (int j = 0; j < NX; ++j) c.Ac(i, j) = J.A(index[i], index[j]);
    c.Bc.row(i) = J.B.row(index[i]);
  }
  c.Bdc.setZero();
  c.Bdc.template block<3, 3>(state_index::kVx, 0).setIdentity();
  return c;
}

}  // namespace

ContinuousModel linearize_at_hover(const plant::QuadrotorParams& prm) {
  return reduce_at_hover<kPaperStates>(prm, 0.0);
}

BasicContinuousModel<kFullStates> linearize_full_at_hover(const plant::QuadrotorParams& prm, double yaw) {
  return reduce_at_hover<kFullStates>(prm, yaw);
}

template <int NX>
BasicDiscreteModel<NX> discretize(const BasicContinuousModel<NX>& c, double dt, Discretization method) {
  QUADMPC_MODEL_TYPES(NX);
  BasicDiscreteModel<NX> d;
  d.dt = dt;
  d.method = method;
  if (method == Discretization::kEuler) {
    d.A = StateMatrix::Identity() + c.Ac * dt;
    d.B = c.Bc * dt;
    d.Bd = c.Bdc * dt;
    return d;
  }
  constexpr int n = kStates + kInputs + kDisturbances;
  Eigen::Matrix<double, n, n> M = Eigen::Matrix<double, n, n>::Zero();
  M.template block<kStates, kStates>(0, 0) = c.Ac * dt;
  M.template block<kStates, kInputs>(0, kStates) = c.Bc * dt;
  M.template block<kStates, kDisturbances>(0, kStates + kInputs) = c.Bdc * dt;
  const Eigen::Matrix<double, n, n> E = M.exp();
  d.A = E.template block<kStates, kStates>(0, 0);
  d.B = E.template block<kStates, kInputs>(0, kStates);
  d.Bd = E.template block<kStates, kDisturbances>(0, kStates + kInputs);
  return d;
}

template BasicDiscreteModel<kPaperStates> discretize(const BasicContinuousModel<kPaperStates>&, double,
                                                     Discretization);
template BasicDiscreteModel<kFullStates> discretize(const BasicContinuousModel<kFullStates>&, double,
                                                    Discretization);


}  // namespace quadmpc::model
