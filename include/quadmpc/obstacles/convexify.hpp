#pragma once
// Obstacle convexification (docs/model.md): each inflated vertical cylinder is
// replaced by the halfplane tangent to it on the drone's side, its normal tilted by a small
// seeded random angle to break the drone / obstacle / goal alignment deadlock.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "quadmpc/common/random.hpp"
#include "quadmpc/obstacles/free_region.hpp"
#include "quadmpc/obstacles/cylinder.hpp"

namespace quadmpc::obstacles {

/// Builds one halfplane per cylinder into out (cleared first). For centre c and inflated radius
/// r_i = radius + inflation: n = R(tilt_i) (p_W - c)/|p_W - c|, halfplane n'(q - c) >= r_i, i.e.
/// normal = n, offset = n'c + r_i. Rotating n about c keeps the line tangent to the inflated
/// circle, so the obstacle stays excluded whatever the tilt.
/// If p_W is at a centre (|p_W - c| < 1e-12 m) the untilted direction is +x of the world.
/// inflation [m] = vehicle radius + safety margin; tilts [rad] (counter-clockwise) has one
/// entry per obstacle, or is empty for no tilt.
/// Throws std::invalid_argument if there are more than kMaxHalfplanes obstacles or the tilt
/// count does not match (bad input, checked before any output is written).
void convexify(std::span<const Cylinder> obstacles, double inflation, const Eigen::Vector2d& p_W,
               std::span<const double> tilts, FreeRegion& out);

/// The halfplane of one cylinder, as convexify builds it (tilt [rad], 0 for none); `index` is
/// the obstacle's index, recorded in the halfplane.
Halfplane tangent_halfplane(const Cylinder& cylinder, double inflation, const Eigen::Vector2d& p_W, double tilt,
                            int index);

/// Fills out with count tilt angles uniform in [-max_tilt, max_tilt) [rad], drawn in order from
/// rng (deterministic for a seed). Reuses out's capacity (no allocation once it is large enough).
void draw_tilts(Random& rng, double max_tilt, int count, std::vector<double>& out);

/// True clearance [m] at time t [s]: min over cylinders of |p_W - c(t)| - (radius + inflation),
/// c(t) the centre of that instant (Cylinder::at), the distance to the nearest inflated surface
/// (negative inside one = collision). +infinity with no obstacles.
double clearance(std::span<const Cylinder> obstacles, double inflation, const Eigen::Vector2d& p_W, double t = 0.0);

}  // namespace quadmpc::obstacles
