#pragma once
// The convex free region of one control step: an intersection of halfplanes on the horizontal
// position (PAPER_NOTES "Constraints"), stored in fixed capacity so the loop never allocates.
#include <array>
#include <cassert>

#include <Eigen/Core>

#include "quadmpc/obstacles/cylinder.hpp"

namespace quadmpc::obstacles {

/// Maximum number of halfplanes (one per obstacle) a FreeRegion holds.
inline constexpr int kMaxHalfplanes = static_cast<int>(kMaxObstacles);

/// The halfplane normal' p_W >= offset on the horizontal position p_W = (x, y) [m].
struct Halfplane {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  ///< unit length, points into the free side
  double offset = 0.0;                                ///< [m]
  int obstacle = -1;                                  ///< index of the obstacle that made it
};

/// Intersection of up to kMaxHalfplanes halfplanes (the whole plane when empty of halfplanes).
class FreeRegion {
 public:
  void clear() { size_ = 0; }
  /// Appends a halfplane; the caller keeps size() < kMaxHalfplanes (a bug otherwise).
  void push_back(const Halfplane& halfplane) {
    assert(size_ < kMaxHalfplanes && "FreeRegion capacity exceeded");
    halfplanes_[static_cast<std::size_t>(size_++)] = halfplane;
  }
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Halfplane& operator[](int i) const {
    assert(i >= 0 && i < size_);
    return halfplanes_[static_cast<std::size_t>(i)];
  }
  const Halfplane* begin() const { return halfplanes_.data(); }
  const Halfplane* end() const { return halfplanes_.data() + size_; }

 private:
  std::array<Halfplane, kMaxHalfplanes> halfplanes_{};
  int size_ = 0;
};

/// Signed slack normal' point - offset [m] of one halfplane (negative = violated).
inline double slack(const Halfplane& halfplane, const Eigen::Vector2d& point) {
  return halfplane.normal.dot(point) - halfplane.offset;
}

/// True when every halfplane holds with margin: normal' point >= offset + margin [m].
bool contains(const FreeRegion& region, const Eigen::Vector2d& point, double margin = 0.0);

/// Largest violation max_i (offset_i - normal_i' point), floored at 0 [m]; 0 when inside.
double max_violation(const FreeRegion& region, const Eigen::Vector2d& point);

}  // namespace quadmpc::obstacles
