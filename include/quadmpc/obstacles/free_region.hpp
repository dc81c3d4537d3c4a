#pragma once
// The convex free region of one control step: an intersection of halfplanes on the horizontal
// position (docs/model.md), stored in fixed capacity so the loop never allocates.
#include <algorithm>
#include <array>
#include <cassert>
#include <span>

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

/// The free region of each predicted stage k >= 1 of a horizon (x_0 is given, so stage 0 has
/// none): one region shared by every stage (obstacles that stand still), or one per stage
/// (entry k - 1; past the end the last one holds). Views, not owners: the planner keeps the data.
class HorizonRegions {
 public:
  HorizonRegions() = default;
  /// Every stage gets `shared` (null: no halfplanes anywhere).
  explicit HorizonRegions(const FreeRegion* shared) : shared_(shared) {}
  /// Stage k gets per_stage[min(k, size) - 1].
  explicit HorizonRegions(std::span<const FreeRegion> per_stage) : per_stage_(per_stage) {}

  /// The region of stage k (null for k = 0 or when there are no halfplanes).
  const FreeRegion* at(int k) const {
    if (k <= 0) return nullptr;
    if (per_stage_.empty()) return shared_;
    const std::size_t i = std::min(static_cast<std::size_t>(k), per_stage_.size()) - 1;
    return &per_stage_[i];
  }

 private:
  const FreeRegion* shared_ = nullptr;
  std::span<const FreeRegion> per_stage_;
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
