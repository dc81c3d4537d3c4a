// The wind component: the constant model gives its acceleration at every instant.
#include <gtest/gtest.h>

#include "quadmpc/wind/wind.hpp"

namespace quadmpc {
namespace {

TEST(Wind, ConstantModelGivesItsAccelerationAtEveryInstant) {
  WindConfig config;
  config.acceleration = Vector3(0.6, -0.5, 0.1);
  const auto wind = wind::make_wind(config, 42);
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
