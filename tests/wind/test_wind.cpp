// The wind component: the constant model gives its acceleration at every instant, gusts have
// their shape and statistics, Dryden turbulence its spectra and autocovariances.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "quadmpc/wind/wind.hpp"

namespace quadmpc {
namespace {

TEST(Wind, ConstantModelGivesItsAccelerationAtEveryInstant) {
  WindConfig config;
  config.acceleration = Vector3(0.6, -0.5, 0.1);
  const auto wind = wind::make_wind(config, 0.1, 42);
  for (const double t : {0.0, 0.1, 3.7, 1e4}) EXPECT_EQ(wind->acceleration(t), config.acceleration) << t;
  EXPECT_EQ(enum_name(WindModelKind::kConstant), "constant");
}

}  // namespace
}  // namespace quadmpc

namespace quadmpc {
namespace {

TEST(Wind, GustsAreOneMinusCosinePulsesOfTheirDurationAtExponentialIntervals) {
  WindConfig config;
  config.model = WindModelKind::kGusts;
  config.acceleration = Vector3(0.3, -0.2, 0.1);
  config.gusts = {.amplitude = 1.5, .duration = 2.0, .interval = 5.0};
  wind::GustWind gusts(config.acceleration, config.gusts, 11);
  double previous_end = 0.0, gap_sum = 0.0, cos_sum = 0.0, sin_sum = 0.0;
  int count = 0;
  for (;;) {
    const double t0 = gusts.gust_start();
    if (t0 > 10000.0) break;
    const Vector3 n = gusts.gust_direction();
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_EQ(n.z(), 0.0);  // horizontal
    EXPECT_GE(t0, previous_end);
    gap_sum += t0 - previous_end;
    cos_sum += n.x(), sin_sum += n.y();
    // The shape: mean before, A/2 at a quarter, A at the middle, A/2 at three quarters, mean after.
    const double T = config.gusts.duration, A = config.gusts.amplitude;
    if (t0 - 0.01 > previous_end) EXPECT_EQ(gusts.acceleration(t0 - 0.01), config.acceleration);
    EXPECT_TRUE(gusts.acceleration(t0 + T / 4).isApprox(config.acceleration + 0.5 * A * n, 1e-12));
    EXPECT_TRUE(gusts.acceleration(t0 + T / 2).isApprox(config.acceleration + A * n, 1e-12));
    EXPECT_TRUE(gusts.acceleration(t0 + 3 * T / 4).isApprox(config.acceleration + 0.5 * A * n, 1e-12));
    EXPECT_TRUE(gusts.acceleration(t0 + T).isApprox(config.acceleration, 1e-12));
    previous_end = t0 + T;
    gusts.acceleration(previous_end + 1e-9);  // past this gust: the next one is drawn
    ++count;
  }
  ASSERT_GT(count, 1000);
  EXPECT_NEAR(gap_sum / count, config.gusts.interval, 0.1 * config.gusts.interval);  // exponential, mean 5 s
  EXPECT_NEAR(cos_sum / count, 0.0, 0.1);  // uniform directions
  EXPECT_NEAR(sin_sum / count, 0.0, 0.1);
  // Same seed, same gusts.
  wind::GustWind a(config.acceleration, config.gusts, 3), b(config.acceleration, config.gusts, 3);
  for (double t = 0.0; t < 100.0; t += 0.1) EXPECT_EQ(a.acceleration(t), b.acceleration(t));
}

}  // namespace
}  // namespace quadmpc

namespace quadmpc {
namespace {

// Dryden oracles (wind.model: dryden) for the turbulent air velocity (u, v, w) [m/s] of
// DrydenWind: the spectra of MIL-F-8785C in temporal frequency omega [rad/s] (one-sided,
// integrating to sigma^2 over [0, inf)) and their autocovariances, at airspeed V.
double dryden_psd(int axis, double sigma, double L, double V, double omega) {
  const double x = L * omega / V;
  if (axis == 0) return sigma * sigma * 2.0 * L / (std::numbers::pi * V) / (1.0 + x * x);
  return sigma * sigma * L / (std::numbers::pi * V) * (1.0 + 3.0 * x * x) / ((1.0 + x * x) * (1.0 + x * x));
}

double dryden_autocovariance(int axis, double sigma, double L, double V, double lag) {
  const double r = lag * V / L;
  return sigma * sigma * (axis == 0 ? 1.0 : 1.0 - r / 2.0) * std::exp(-r);
}

DrydenConfig test_turbulence() {
  // Time scales L / V of 2, 1.5 and 1 s; different intensities, so a swapped axis shows.
  return {.intensity = Vector3(1.0, 0.7, 0.4),
          .length_scale = Vector3(8.0, 6.0, 4.0),
          .airspeed = 4.0,
          .drag_coefficient = 0.5};
}

TEST(Wind, DrydenSampleSpectrumMatchesTheAnalyticSpectrumOverADecade) {
  // Averaged Hann-windowed periodograms of 2,000 seeds x 2,048 periods of 0.1 s (Nyquist
  // 31 rad/s), in fifth-of-a-decade bands over the decade [0.3, 3] V / L of each axis around its
  // corner frequency V / L, against the analytic spectrum averaged over the same bins.
  const DrydenConfig c = test_turbulence();
  const double dt = 0.1;
  const int n = 2048, seeds = 2000;
  std::vector<double> window(n);
  double window_power = 0.0;
  for (int i = 0; i < n; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * i / n));
    window_power += window[i] * window[i];
  }
  Eigen::FFT<double> fft;
  std::array<std::vector<double>, 3> psd;
  for (auto& p : psd) p.assign(n / 2 + 1, 0.0);
  std::array<std::vector<double>, 3> series;
  for (auto& s : series) s.resize(n);
  std::vector<std::complex<double>> spectrum;
  for (int seed = 1; seed <= seeds; ++seed) {
    wind::DrydenWind wind(Vector3::Zero(), c, dt, static_cast<std::uint64_t>(seed));
    for (int i = 0; i < n; ++i) {
      wind.acceleration(i * dt);
      for (int axis = 0; axis < 3; ++axis) series[axis][i] = window[i] * wind.air_velocity()[axis];
    }
    for (int axis = 0; axis < 3; ++axis) {
      fft.fwd(spectrum, series[axis]);
      for (int m = 0; m <= n / 2; ++m)
        psd[axis][m] += dt / std::numbers::pi * std::norm(spectrum[m]) / window_power / seeds;
    }
  }
  const double d_omega = 2.0 * std::numbers::pi / (n * dt);
  for (int axis = 0; axis < 3; ++axis) {
    const double L = c.length_scale[axis], corner = c.airspeed / L;
    for (int band = 0; band < 5; ++band) {
      const double lo = 0.3 * corner * std::pow(10.0, band / 5.0), hi = lo * std::pow(10.0, 0.2);
      double estimated = 0.0, analytic = 0.0;
      int bins = 0;
      for (int m = static_cast<int>(std::ceil(lo / d_omega)); m * d_omega < hi; ++m, ++bins) {
        estimated += psd[axis][m];
        analytic += dryden_psd(axis, c.intensity[axis], L, c.airspeed, m * d_omega);
      }
      ASSERT_GE(bins, 3);
      EXPECT_NEAR(estimated / analytic, 1.0, 0.1) << "axis " << axis << ", band from " << lo << " rad/s";
    }
  }
}

TEST(Wind, DrydenSeriesHasTheContinuousAutocovarianceAtAnyPeriod) {
  // The exact discretization: variance sigma^2 and the autocovariance of the continuous
  // process at lags 1 to 3 periods, for periods a quarter of the shortest time scale up to twice
  // the longest one (an Euler step of the filters would miss both).
  const DrydenConfig c = test_turbulence();
  for (const double dt : {0.25, 1.0, 4.0}) {
    wind::DrydenWind wind(Vector3::Zero(), c, dt, 7);
    const int n = 1'000'000, lags = 3;
    std::vector<Vector3> v(n);
    for (int i = 0; i < n; ++i) {
      wind.acceleration(i * dt);
      v[i] = wind.air_velocity();
    }
    for (int axis = 0; axis < 3; ++axis) {
      const double var = c.intensity[axis] * c.intensity[axis];
      for (int lag = 0; lag <= lags; ++lag) {
        double sum = 0.0;
        for (int i = 0; i + lag < n; ++i) sum += v[i][axis] * v[i + lag][axis];
        const double expected =
            dryden_autocovariance(axis, c.intensity[axis], c.length_scale[axis], c.airspeed, lag * dt);
        EXPECT_NEAR(sum / (n - lag), expected, 0.015 * var)
            << "dt " << dt << ", axis " << axis << ", lag " << lag;
      }
    }
  }
  // The first sample is drawn from the stationary distribution: variance sigma^2 over seeds.
  Vector3 first_var = Vector3::Zero();
  const int seeds = 20000;
  for (int seed = 0; seed < seeds; ++seed) {
    wind::DrydenWind wind(Vector3::Zero(), c, 0.1, seed);
    wind.acceleration(0.0);
    first_var += wind.air_velocity().cwiseAbs2() / seeds;
  }
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR(first_var[axis], c.intensity[axis] * c.intensity[axis],
                0.04 * c.intensity[axis] * c.intensity[axis]);
}

TEST(Wind, DrydenAccelerationIsTheMeanPlusDragTimesTheAirVelocityAlongTheMeanWind) {
  DrydenConfig c = test_turbulence();
  const Vector3 mean(0.3, -0.4, 0.1);  // horizontal direction (0.6, -0.8)
  WindConfig config;
  config.model = WindModelKind::kDryden;
  config.acceleration = mean;
  config.dryden = c;
  const auto from_config = wind::make_wind(config, 0.1, 5);
  wind::DrydenWind wind(mean, c, 0.1, 5);
  const Vector3 e_u(0.6, -0.8, 0.0), e_v(0.8, 0.6, 0.0), e_w(0.0, 0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Vector3 a = wind.acceleration(k * 0.1);
    const Vector3 v = wind.air_velocity();
    EXPECT_TRUE(a.isApprox(mean + c.drag_coefficient * (v[0] * e_u + v[1] * e_v + v[2] * e_w), 1e-12)) << k;
    EXPECT_EQ(from_config->acceleration(k * 0.1), a) << k;
  }
  EXPECT_EQ(enum_name(WindModelKind::kDryden), "dryden");
  // No horizontal mean: u along x, v along y.
  wind::DrydenWind still(Vector3(0.0, 0.0, 0.2), c, 0.1, 5);
  EXPECT_EQ(still.axes(), Matrix3::Identity());
  // Zero intensity: the mean wind alone.
  c.intensity.setZero();
  wind::DrydenWind calm(mean, c, 0.1, 5);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(calm.acceleration(k * 0.1), mean);
}

TEST(Wind, DrydenStaysFiniteAndStationaryAtExtremeTimeScales) {
  // dt V / L from 1e-12 (a frozen series: the noise covariance of order (dt V / L)^3 computed
  // without cancellation) to 1e6 (independent draws).
  for (const double L : {1e11, 1e-5}) {
    DrydenConfig c = test_turbulence();
    c.length_scale.setConstant(L);
    wind::DrydenWind wind(Vector3::Zero(), c, 0.1, 9);
    wind.acceleration(0.0);
    const Vector3 first = wind.air_velocity();
    Vector3 sum_sq = Vector3::Zero();
    const int n = 20000;
    for (int k = 1; k <= n; ++k) {
      wind.acceleration(k * 0.1);
      ASSERT_TRUE(wind.air_velocity().allFinite()) << L << " " << k;
      sum_sq += wind.air_velocity().cwiseAbs2() / n;
    }
    if (L > 1.0) {
      EXPECT_TRUE(wind.air_velocity().isApprox(first, 1e-4)) << wind.air_velocity().transpose();
    } else {
      for (int axis = 0; axis < 3; ++axis)
        EXPECT_NEAR(sum_sq[axis], c.intensity[axis] * c.intensity[axis],
                    0.05 * c.intensity[axis] * c.intensity[axis]);
    }
  }
}

TEST(Wind, DrydenSameSeedSameSeriesOtherSeedOtherSeries) {
  const DrydenConfig c = test_turbulence();
  wind::DrydenWind a(Vector3::Zero(), c, 0.1, 3), b(Vector3::Zero(), c, 0.1, 3),
      other(Vector3::Zero(), c, 0.1, 4);
  int differing = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vector3 x = a.acceleration(k * 0.1);
    EXPECT_EQ(x, b.acceleration(k * 0.1)) << k;
    differing += (x - other.acceleration(k * 0.1)).cwiseAbs().minCoeff() > 0.0;
  }
  EXPECT_EQ(differing, 1000);
}

}  // namespace
}  // namespace quadmpc
