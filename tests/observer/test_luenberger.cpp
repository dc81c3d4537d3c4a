#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "quadmpc/design/pole_placement.hpp"
#include "quadmpc/observer/luenberger.hpp"

using namespace quadmpc;

namespace {
const std::vector<std::complex<double>> kPaperEigenvalues{-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3,
                                                          0.3,  0.6,  0.6,  -0.05, -0.05, -0.05};
model::DiscreteModel paper_model(Discretization method) {
  const auto prm = plant::QuadrotorParams::from(VehicleParams{}, 9.81);
  return model::discretize(model::linearize_at_hover(prm), 0.1, method);
}
}  // namespace

TEST(Observer, AugmentedModelHasConstantDisturbance) {
  const auto m = paper_model(Discretization::kZoh);
  const auto a = observer::augment(m);
  EXPECT_EQ((a.A.bottomLeftCorner<3, 10>().cwiseAbs().maxCoeff()), 0.0);  // d+ = d (not the paper's typo)
  EXPECT_EQ(((a.A.bottomRightCorner<3, 3>() - Matrix3::Identity()).cwiseAbs().maxCoeff()), 0.0);
  EXPECT_EQ(((a.A.topRightCorner<10, 3>() - m.Bd).cwiseAbs().maxCoeff()), 0.0);
}

TEST(Observer, PlacesThePaperEigenvaluesForBothDiscretizations) {
  for (auto method : {Discretization::kEuler, Discretization::kZoh}) {
    const auto m = paper_model(method);
    const auto d = observer::design_observer(m, kPaperEigenvalues);
    ASSERT_TRUE(d.ok) << d.error;
    EXPECT_EQ(d.observability_rank, 10);
    EXPECT_EQ(d.hautus_rank, 13);
    // Independent check of the achieved spectrum of A_aug - L C_aug.
    const auto a = observer::augment(m);
    const AugmentedMatrix Acl = a.A - d.L * a.C;
    Eigen::EigenSolver<AugmentedMatrix> es(Acl);
    std::vector<std::complex<double>> got(es.eigenvalues().data(), es.eigenvalues().data() + kAugmented);
    EXPECT_LT(design::match_eigenvalues(kPaperEigenvalues, got, nullptr), 1e-4);
  }
}

TEST(Observer, CurrentFormErrorDynamicsAreTheDesignedOnes) {
  // e_k = (I - L_f C) A e_{k-1}: same spectrum as A - L C; checked by hand on a linear rollout.
  const auto m = paper_model(Discretization::kZoh);
  const auto d = observer::design_observer(m, kPaperEigenvalues);
  ASSERT_TRUE(d.ok);
  const auto a = observer::augment(m);
  observer::LuenbergerObserver obs(a, d.L);
  const AugmentedMatrix E = (AugmentedMatrix::Identity() - obs.filter_gain() * a.C) * a.A;
  Eigen::EigenSolver<AugmentedMatrix> es(E);
  std::vector<std::complex<double>> got(es.eigenvalues().data(), es.eigenvalues().data() + kAugmented);
  EXPECT_LT(design::match_eigenvalues(kPaperEigenvalues, got, nullptr), 1e-4);

  // True linear system with a constant wind, no noise.
  AugmentedVector z = AugmentedVector::Zero();
  z.head<3>() = Vector3(1.0, 2.0, 1.0);
  z.tail<3>() = Vector3(0.5, -0.3, 0.2);
  obs.reset(a.C * z);
  AugmentedVector err = obs.augmented() - z;
  for (int k = 0; k < 60; ++k) {
    const InputVector u(0.01 * k, -0.02, 0.0, 0.01);
    z = a.A * z + a.B * u;
    obs.update(u, a.C * z);
    err = E * err;
    EXPECT_LT((obs.augmented() - z - err).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
  EXPECT_LT((obs.disturbance() - z.tail<3>()).norm(), 1e-6);
}
