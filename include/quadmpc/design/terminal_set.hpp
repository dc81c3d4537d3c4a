#pragma once
// The largest ellipsoidal terminal set {e : e'Pe <= c} inside the linear constraints on the
// deviation e = s - s_r (docs/model.md). For a row a'e <= b with b >= 0,
//   max_{e'Pe <= c} a'e = sqrt(c a'P^-1 a),  so  c_max = min_i b_i^2 / (a_i'P^-1 a_i),
// attained at e* = sqrt(c) P^-1 a / sqrt(a'P^-1 a).
#include <Eigen/Core>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "quadmpc/common/types.hpp"

namespace quadmpc::design {

/// One linear constraint on the deviation: a'e <= b, where b is the slack at the target.
struct DeviationConstraint {
  Eigen::VectorXd a;  ///< nx
  double b = 0.0;     ///< slack of the constraint at e = 0; negative means the target violates it
  std::string name;   ///< e.g. "phi<=max_tilt", "u2>=lower", "halfplane 3"
};

/// The exact largest level and the constraint that limits it.
struct TerminalLevel {
  double c_max = std::numeric_limits<double>::infinity();  ///< +inf if nothing binds
  std::string binding;     ///< name of the binding row ("" if none)
  int binding_index = -1;  ///< index of the binding row (-1 if none)
};

/// c_max = min_i b_i^2 / (a_i'P^-1 a_i) over the rows. A row with b < 0 (target outside
/// the constraint) gives c_max = 0 and binds (the most violated such row); a row with
/// a = 0 and b >= 0 never binds. Ties go to the lowest index.
/// Throws std::invalid_argument if P is not square symmetric positive definite, a row has
/// the wrong length, or a value is not finite.
TerminalLevel largest_terminal_level(const Eigen::MatrixXd& P,
                                     const std::vector<DeviationConstraint>& rows);

/// Horizontal halfplane n'(x, y) >= offset on the position (obstacle tangent, frozen in
/// stage 2). n need not be unit length.
struct PositionHalfplane {
  Eigen::Vector2d n = Eigen::Vector2d::UnitX();
  double offset = 0.0;  // [m] times |n|
};

/// Stage-2 constraints as rows on e, with u = u_r - K e (u = -K e about the target):
///   "phi<=max_tilt", "phi>=-max_tilt", "theta<=max_tilt", "theta>=-max_tilt"
///       (a = +-unit row 6 or 7, b = max_tilt -+ s_r),
///   "u<i><=upper", "u<i>>=lower", i = 1..4 (rotor numbering of the paper)
///       ((-K_i) e <= u_ub_i - u_r_i and K_i e <= u_r_i - u_lb_i),
///   "halfplane <j>", j = 0-based index into halfplanes
///       (a = -[n_x, n_y, 0, ...], b = n'p_r - offset).
/// Order: tilt rows, then input rows (upper, lower per input), then halfplanes.
/// max_tilt [rad]; u_lb, u_ub [N] deviation from hover (paper: -+ m g / 4).
std::vector<DeviationConstraint> terminal_constraints(
    const Eigen::Ref<const Eigen::VectorXd>& s_r, const InputVector& u_r, const Eigen::MatrixXd& K, double max_tilt,
    const InputVector& u_lb, const InputVector& u_ub,
    const std::vector<PositionHalfplane>& halfplanes);

/// Number of rows terminal_constraints gives for `halfplanes` halfplanes.
inline std::size_t terminal_constraint_count(std::size_t halfplanes) {
  return 4 + 2 * static_cast<std::size_t>(kInputs) + halfplanes;
}

/// The slacks b of terminal_constraints' rows (same order, same formulas) into b, which must
/// hold terminal_constraint_count(halfplanes.size()) entries.
void terminal_slacks(const Eigen::Ref<const Eigen::VectorXd>& s_r, const InputVector& u_r, double max_tilt,
                     const InputVector& u_lb, const InputVector& u_ub,
                     const std::vector<PositionHalfplane>& halfplanes, std::span<double> b);

/// The stage-2 terminal level about a moving target with fixed K, bounds and frozen halfplanes.
/// The rows' directions a_i do not depend on the target, so a_i'P^-1 a_i is computed once (by
/// the same operations as largest_terminal_level) and each level() is one pass over the slacks,
/// without allocation: the same c_max and binding row as
/// largest_terminal_level(P, terminal_constraints(s_r, u_r, K, max_tilt, u_lb, u_ub, halfplanes)).
/// The constructor throws as largest_terminal_level does.
class TerminalLevelTable {
 public:
  TerminalLevelTable(const Eigen::MatrixXd& P, const Eigen::MatrixXd& K, double max_tilt,
                     const InputVector& u_lb, const InputVector& u_ub,
                     std::vector<PositionHalfplane> halfplanes);
  struct Level {
    double c_max = std::numeric_limits<double>::infinity();
    int binding_index = -1;  ///< -1 if nothing binds
  };
  Level level(const Eigen::Ref<const Eigen::VectorXd>& s_r, const InputVector& u_r);
  const std::string& name(int row) const { return names_.at(static_cast<std::size_t>(row)); }

 private:
  double max_tilt_;
  InputVector u_lb_, u_ub_;
  std::vector<PositionHalfplane> halfplanes_;
  std::vector<double> q_;  // a_i'P^-1 a_i
  std::vector<std::string> names_;
  std::vector<double> b_;  // slack workspace
};

}  // namespace quadmpc::design
