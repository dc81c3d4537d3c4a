#include "quadmpc/model/nonlinear_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/AutoDiff>

#include "quadmpc/model/linear_model.hpp"

namespace quadmpc::model {

namespace {

constexpr const int (&kPlantOf)[kFullStates] = ModelStates<kFullStates>::plant_index;

// The directions forward AD carries: the attitude and the body rates, then the inputs. The
// positions and velocities need none: the right-hand side does not read them (p' = v, and
// v' depends on the attitude, the forces and the wind only), so through any number of RK4
// steps d s+/d p = [I; 0] and d s+/d v = [dt I; I; 0] exactly.
constexpr int kAttitudeStates[6] = {state_index::kPhi, state_index::kTheta, state_index::kPsi,
                                    state_index::kPhiDot, state_index::kThetaDot, state_index::kR};
constexpr int kDirections = 6 + kInputs;
using Derivative = Eigen::Matrix<double, kDirections, 1>;
using AD = Eigen::AutoDiffScalar<Derivative>;

/// One period of RK4 steps in the plant's state order, forces F [N] and wind a held.
template <typename Scalar>
Eigen::Matrix<Scalar, kPlantStates, 1> integrate(const plant::QuadrotorParams& prm,
                                                 Eigen::Matrix<Scalar, kPlantStates, 1> x,
                                                 const Eigen::Matrix<Scalar, kInputs, 1>& F,
                                                 const Eigen::Matrix<Scalar, 3, 1>& a, double dt, int substeps) {
  using Vec = Eigen::Matrix<Scalar, kPlantStates, 1>;
  const Scalar h(dt / substeps);
  const Scalar half = h * 0.5, sixth = h / 6.0;
  for (int i = 0; i < substeps; ++i) {
    const Vec k1 = plant::dynamics<Scalar>(prm, x, F, a);
    const Vec k2 = plant::dynamics<Scalar>(prm, Vec(x + half * k1), F, a);
    const Vec k3 = plant::dynamics<Scalar>(prm, Vec(x + half * k2), F, a);
    const Vec k4 = plant::dynamics<Scalar>(prm, Vec(x + h * k3), F, a);
    x += sixth * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

}  // namespace

NonlinearModel::NonlinearModel(const plant::QuadrotorParams& params, double dt, int substeps)
    : params_(params), dt_(dt), substeps_(substeps) {
  if (!(dt > 0.0) || substeps < 1) throw std::invalid_argument("NonlinearModel: dt > 0 and substeps >= 1 expected");
}

NonlinearModel::State NonlinearModel::step(const State& s, const InputVector& u, const DisturbanceVector& d) const {
  PlantState x;
  for (int i = 0; i < kFullStates; ++i) x(kPlantOf[i]) = s(i);
  const InputVector F = u + InputVector::Constant(params_.hover_force());
  const PlantState xn = integrate<double>(params_, x, F, Vector3(d), dt_, substeps_);
  State out;
  for (int i = 0; i < kFullStates; ++i) out(i) = xn(kPlantOf[i]);
  return out;
}

NonlinearModel::State NonlinearModel::linearize(const State& s, const InputVector& u, const DisturbanceVector& d,
                                                StateJacobian& A, InputJacobian& B) const {
  Eigen::Matrix<AD, kPlantStates, 1> x;
  for (int i = 0; i < kFullStates; ++i) x(kPlantOf[i]) = AD(s(i), Derivative::Zero());
  for (int j = 0; j < 6; ++j) x(kPlantOf[kAttitudeStates[j]]).derivatives()(j) = 1.0;
  Eigen::Matrix<AD, kInputs, 1> F;
  for (int j = 0; j < kInputs; ++j) F(j) = AD(u(j) + params_.hover_force(), kDirections, 6 + j);
  Eigen::Matrix<AD, 3, 1> a;
  for (int j = 0; j < 3; ++j) a(j) = AD(d(j), Derivative::Zero());
  const Eigen::Matrix<AD, kPlantStates, 1> xn = integrate<AD>(params_, x, F, a, dt_, substeps_);

  State out;
  A.setZero();
  for (int i = 0; i < kFullStates; ++i) {
    const AD& v = xn(kPlantOf[i]);
    out(i) = v.value();
    for (int j = 0; j < 6; ++j) A(i, kAttitudeStates[j]) = v.derivatives()(j);
    B.row(i) = v.derivatives().tail<kInputs>().transpose();
  }
  for (int axis = 0; axis < 3; ++axis) {
    A(state_index::kX + axis, state_index::kX + axis) = 1.0;
    A(state_index::kX + axis, state_index::kVx + axis) = dt_;
    A(state_index::kVx + axis, state_index::kVx + axis) = 1.0;
  }
  return out;
}

HoverTrim hover_trim(const plant::QuadrotorParams& params, double yaw, const DisturbanceVector& d) {
  // Thrust direction n in the world: R(eta) e3 = (g e3 - d) / |g e3 - d|. Undo the yaw:
  // Rz(-psi) n = Ry(theta) Rx(phi) e3 = [sin(theta) cos(phi), -sin(phi), cos(theta) cos(phi)].
  const Vector3 f = Vector3(0.0, 0.0, params.gravity) - Vector3(d);
  const double norm = f.norm();
  HoverTrim t;
  if (!(norm > 0.0)) {  // free fall: no thrust holds it, and any attitude will do
    t.u = InputVector::Constant(-params.hover_force());
    return t;
  }
  const Vector3 n = f / norm;
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const Vector3 b(c * n.x() + sn * n.y(), -sn * n.x() + c * n.y(), n.z());
  t.phi = std::asin(std::clamp(-b.y(), -1.0, 1.0));
  t.theta = std::atan2(b.x(), b.z());
  t.u = InputVector::Constant(params.mass * norm / 4.0 - params.hover_force());
  return t;
}

}  // namespace quadmpc::model
