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
