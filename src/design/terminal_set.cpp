#include "quadmpc/design/terminal_set.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace quadmpc::design {

TerminalLevel largest_terminal_level(const Eigen::MatrixXd& P,
                                     const std::vector<DeviationConstraint>& rows) {
  const Eigen::Index n = P.rows();
  if (n < 1 || P.cols() != n || !P.allFinite())
    throw std::invalid_argument("largest_terminal_level: P must be a finite non-empty square matrix");
  const double p_scale = std::max(1.0, P.cwiseAbs().maxCoeff());
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-10 * p_scale)
    throw std::invalid_argument("largest_terminal_level: P must be symmetric");
  const Eigen::LLT<Eigen::MatrixXd> chol(P);
  if (chol.info() != Eigen::Success)
    throw std::invalid_argument("largest_terminal_level: P must be positive definite");

  TerminalLevel level;
  // First pass: a target outside some constraint leaves no terminal set at all.
  double worst_b = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.a.size() != n || !r.a.allFinite() || !std::isfinite(r.b))
      throw std::invalid_argument("largest_terminal_level: row " + std::to_string(i) + " (" +
                                  r.name + ") must have " + std::to_string(n) +
                                  " finite coefficients and a finite bound");
    if (r.b < worst_b) {
      worst_b = r.b;
      level.c_max = 0.0;
      level.binding = r.name;
      level.binding_index = static_cast<int>(i);
    }
  }
  if (level.binding_index >= 0) return level;

  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    // a'P^-1 a = |L^-1 a|^2 with P = L L'.
    const double q = chol.matrixL().solve(r.a).squaredNorm();
    if (!(q > 0.0)) continue;  // a = 0: 0 <= b always holds
    const double c = r.b * r.b / q;
    if (c < level.c_max) {
      level.c_max = c;
      level.binding = r.name;
      level.binding_index = static_cast<int>(i);
    }
  }
  return level;
}

std::vector<DeviationConstraint> terminal_constraints(
    const StateVector& s_r, const InputVector& u_r, const GainMatrix& K, double max_tilt,
    const InputVector& u_lb, const InputVector& u_ub,
    const std::vector<PositionHalfplane>& halfplanes) {
  if (!(max_tilt >= 0.0)) throw std::invalid_argument("terminal_constraints: max_tilt must be >= 0");
  std::vector<DeviationConstraint> rows;
  rows.reserve(4 + 2 * kInputs + halfplanes.size());
  auto unit = [](int i, double sign) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(kStates);
    a(i) = sign;
    return a;
  };
  const struct { int index; const char* name; } tilts[] = {
      {state_index::kPhi, "phi"}, {state_index::kTheta, "theta"}};
  for (const auto& t : tilts) {
    rows.push_back({unit(t.index, 1.0), max_tilt - s_r(t.index), std::string(t.name) + "<=max_tilt"});
    rows.push_back({unit(t.index, -1.0), max_tilt + s_r(t.index), std::string(t.name) + ">=-max_tilt"});
  }
  for (int i = 0; i < kInputs; ++i) {
    std::string u = "u";  // append, not "lit" + str: GCC 12 -Wrestrict false positive
    u += std::to_string(i + 1);
    const Eigen::VectorXd k_i = K.row(i).transpose();
    rows.push_back({-k_i, u_ub(i) - u_r(i), u + "<=upper"});
    rows.push_back({k_i, u_r(i) - u_lb(i), u + ">=lower"});
  }
  const Eigen::Vector2d p_r(s_r(state_index::kX), s_r(state_index::kY));
  for (std::size_t j = 0; j < halfplanes.size(); ++j) {
    const auto& h = halfplanes[j];
    Eigen::VectorXd a = Eigen::VectorXd::Zero(kStates);
    a(state_index::kX) = -h.n.x();
    a(state_index::kY) = -h.n.y();
    std::string name = "halfplane ";
    name += std::to_string(j);
    rows.push_back({a, h.n.dot(p_r) - h.offset, std::move(name)});
  }
  return rows;
}

}  // namespace quadmpc::design
