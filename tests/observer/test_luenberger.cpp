#include <gtest/gtest.h>


#include "quadmpc/design/pole_placement.hpp"
#include "quadmpc/design/spectrum.hpp"
#include "quadmpc/observer/luenberger.hpp"

using namespace quadmpc;

namespace {
const std::vector<std::complex<double>> kPaperEigenvalues{-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3,
                                                          0.3,  0.6,  0.6,  -0.05, -0.05, -0.05};
model::DiscreteModel paper_model(Discretization method) {
  const auto prm = plant::QuadrotorParams::from(VehicleParams{}, 9.81);
  return model::discretize(model::linearize_at_hover(prm), 0.1, method);
}
/// The 12-state model at hover with yaw 0.7 rad.
model::BasicDiscreteModel<kFullStates> full_model(Discretization method) {
  const auto prm = plant::QuadrotorParams::from(VehicleParams{}, 9.81);
  return model::discretize(model::linearize_full_at_hover(prm, 0.7), 0.1, method);
}

/// The design of m from the 13 configured eigenvalues, by `method`, places `expected` (all
/// nx + 3 of them): checked on the spectrum of A_aug - L C_aug computed here.
template <int NX>
void expect_placed(const model::BasicDiscreteModel<NX>& m, ObserverDesignMethod method,
                   const std::vector<std::complex<double>>& expected) {
  QUADMPC_MODEL_TYPES(NX);
  const auto d = observer::design_observer(m, kPaperEigenvalues, method);
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.observability_rank, NX);
  EXPECT_EQ(d.hautus_rank, kAugmented);
  const auto a = observer::augment(m);
  const AugmentedMatrix Acl = a.A - d.L * a.C;
  std::vector<std::complex<double>> got = design::eigenvalues(Acl);
  ASSERT_EQ(expected.size(), got.size());
  EXPECT_LT(design::match_eigenvalues(expected, got, nullptr), 1e-4);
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
  for (auto method : {Discretization::kEuler, Discretization::kZoh})
    expect_placed(paper_model(method), ObserverDesignMethod::kPlace, kPaperEigenvalues);
}

TEST(Observer, FullModelPlacesTheFifteenEigenvaluesWithBothDesigns) {
  // docs/model.md: the 13 configured ones, then 0.3 and 0.6 for psi and r.
  std::vector<std::complex<double>> fifteen = kPaperEigenvalues;
  fifteen.insert(fifteen.end(), {0.3, 0.6});
  for (auto method : {Discretization::kEuler, Discretization::kZoh}) {
    for (auto design : {ObserverDesignMethod::kPlace, ObserverDesignMethod::kDecoupled})
      expect_placed(full_model(method), design, fifteen);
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
  std::vector<std::complex<double>> got = design::eigenvalues(E);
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
