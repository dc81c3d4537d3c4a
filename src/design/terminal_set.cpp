#include "quadmpc/design/terminal_set.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace quadmpc::design {

namespace {

/// The Cholesky factor of P after the checks largest_terminal_level documents.
Eigen::LLT<Eigen::MatrixXd> checked_cholesky(const Eigen::MatrixXd& P) {
  const Eigen::Index n = P.rows();
  if (n < 1 || P.cols() != n || !P.allFinite())
    throw std::invalid_argument("largest_terminal_level: P must be a finite non-empty square matrix");
  const double p_scale = std::max(1.0, P.cwiseAbs().maxCoeff());
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-10 * p_scale)
    throw std::invalid_argument("largest_terminal_level: P must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> chol(P);
  if (chol.info() != Eigen::Success)
    throw std::invalid_argument("largest_terminal_level: P must be positive definite");
  return chol;
}

/// a'P^-1 a = |L^-1 a|^2 with P = L L'.
double inverse_quadratic(const Eigen::LLT<Eigen::MatrixXd>& chol, const Eigen::VectorXd& a) {
  return chol.matrixL().solve(a).squaredNorm();
}

/// The level from the rows' slacks b and q = a'P^-1 a: a target outside some row (b < 0) leaves
/// no terminal set (the most violated row binds), else c_max = min b^2 / q over q > 0.
/// Ties go to the lowest index.
TerminalLevelTable::Level select_level(std::span<const double> b, std::span<const double> q) {
  TerminalLevelTable::Level level;
  double worst_b = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b[i] < worst_b) {
      worst_b = b[i];
      level.c_max = 0.0;
      level.binding_index = static_cast<int>(i);
    }
  }
  if (level.binding_index >= 0) return level;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(q[i] > 0.0)) continue;  // a = 0: 0 <= b always holds
    const double c = b[i] * b[i] / q[i];
    if (c < level.c_max) {
      level.c_max = c;
      level.binding_index = static_cast<int>(i);
    }
  }
  return level;
}

}  // namespace

TerminalLevel largest_terminal_level(const Eigen::MatrixXd& P,
                                     const std::vector<DeviationConstraint>& rows) {
  const Eigen::LLT<Eigen::MatrixXd> chol = checked_cholesky(P);
  const Eigen::Index n = P.rows();
  std::vector<double> b(rows.size()), q(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.a.size() != n || !r.a.allFinite() || !std::isfinite(r.b))
      throw std::invalid_argument("largest_terminal_level: row " + std::to_string(i) + " (" +
                                  r.name + ") must have " + std::to_string(n) +
                                  " finite coefficients and a finite bound");
    b[i] = r.b;
    q[i] = inverse_quadratic(chol, r.a);
  }
  const TerminalLevelTable::Level l = select_level(b, q);
  TerminalLevel level;
  level.c_max = l.c_max;
  level.binding_index = l.binding_index;
  if (l.binding_index >= 0) level.binding = rows[static_cast<std::size_t>(l.binding_index)].name;
  return level;
}

TerminalLevelTable::TerminalLevelTable(const Eigen::MatrixXd& P, const Eigen::MatrixXd& K,
                                       double max_tilt, const InputVector& u_lb,
                                       const InputVector& u_ub,
                                       std::vector<PositionHalfplane> halfplanes)
    : max_tilt_(max_tilt), u_lb_(u_lb), u_ub_(u_ub), halfplanes_(std::move(halfplanes)) {
  const Eigen::LLT<Eigen::MatrixXd> chol = checked_cholesky(P);
  if (P.rows() != K.cols())
    throw std::invalid_argument("TerminalLevelTable: P must be " + std::to_string(K.cols()) + " x " +
                                std::to_string(K.cols()) + " (the columns of K)");
  // The directions at any target (they do not depend on it); the slacks come from level().
  const std::vector<DeviationConstraint> rows = terminal_constraints(
      Eigen::VectorXd::Zero(K.cols()), InputVector::Zero(), K, max_tilt_, u_lb_, u_ub_, halfplanes_);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].a.allFinite() || !std::isfinite(rows[i].b))
      throw std::invalid_argument("largest_terminal_level: row " + std::to_string(i) + " (" +
                                  rows[i].name + ") must have finite coefficients and bound");
    q_.push_back(inverse_quadratic(chol, rows[i].a));
    names_.push_back(rows[i].name);
  }
  b_.resize(rows.size());
}

TerminalLevelTable::Level TerminalLevelTable::level(const Eigen::Ref<const Eigen::VectorXd>& s_r, const InputVector& u_r) {
  terminal_slacks(s_r, u_r, max_tilt_, u_lb_, u_ub_, halfplanes_, b_);
  for (std::size_t i = 0; i < b_.size(); ++i) {
    if (!std::isfinite(b_[i]))
      throw std::invalid_argument("largest_terminal_level: row " + std::to_string(i) + " (" +
                                  names_[i] + ") must have a finite bound");
  }
  return select_level(b_, q_);
}

void terminal_slacks(const Eigen::Ref<const Eigen::VectorXd>& s_r, const InputVector& u_r, double max_tilt,
                     const InputVector& u_lb, const InputVector& u_ub,
                     const std::vector<PositionHalfplane>& halfplanes, std::span<double> b) {
  if (b.size() != terminal_constraint_count(halfplanes.size()))
    throw std::invalid_argument("terminal_slacks: b has the wrong size");
  std::size_t r = 0;
  for (const int t : {state_index::kPhi, state_index::kTheta}) {
    b[r++] = max_tilt - s_r(t);
    b[r++] = max_tilt + s_r(t);
  }
  for (int i = 0; i < kInputs; ++i) {
    b[r++] = u_ub(i) - u_r(i);
    b[r++] = u_r(i) - u_lb(i);
  }
  const Eigen::Vector2d p_r(s_r(state_index::kX), s_r(state_index::kY));
  for (const auto& h : halfplanes) b[r++] = h.n.dot(p_r) - h.offset;
}

std::vector<DeviationConstraint> terminal_constraints(
    const Eigen::Ref<const Eigen::VectorXd>& s_r, const InputVector& u_r, const Eigen::MatrixXd& K, double max_tilt,
    const InputVector& u_lb, const InputVector& u_ub,
    const std::vector<PositionHalfplane>& halfplanes) {
  if (!(max_tilt >= 0.0)) throw std::invalid_argument("terminal_constraints: max_tilt must be >= 0");
  std::vector<double> b(terminal_constraint_count(halfplanes.size()));
  terminal_slacks(s_r, u_r, max_tilt, u_lb, u_ub, halfplanes, b);
  std::vector<DeviationConstraint> rows;
  rows.reserve(b.size());
  std::size_t r = 0;  // the row being added: b[r] is its slack
  auto unit = [&K](int i, double sign) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(K.cols());
    a(i) = sign;
    return a;
  };
  const struct { int index; const char* name; } tilts[] = {
      {state_index::kPhi, "phi"}, {state_index::kTheta, "theta"}};
  for (const auto& t : tilts) {
    rows.push_back({unit(t.index, 1.0), b[r++], std::string(t.name) + "<=max_tilt"});
    rows.push_back({unit(t.index, -1.0), b[r++], std::string(t.name) + ">=-max_tilt"});
  }
  for (int i = 0; i < kInputs; ++i) {
    std::string u = "u";  // append, not "lit" + str: GCC 12 -Wrestrict false positive
    u += std::to_string(i + 1);
    const Eigen::VectorXd k_i = K.row(i).transpose();
    rows.push_back({-k_i, b[r++], u + "<=upper"});
    rows.push_back({k_i, b[r++], u + ">=lower"});
  }
  for (std::size_t j = 0; j < halfplanes.size(); ++j) {
    const auto& h = halfplanes[j];
    Eigen::VectorXd a = Eigen::VectorXd::Zero(K.cols());
    a(state_index::kX) = -h.n.x();
    a(state_index::kY) = -h.n.y();
    std::string name = "halfplane ";
    name += std::to_string(j);
    rows.push_back({a, b[r++], std::move(name)});
  }
  return rows;
}

}  // namespace quadmpc::design
