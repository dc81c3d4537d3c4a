#pragma once
// Settings of the riccati interior point method: the common SolverSettings and the backend's
// RiccatiOptions (public, in riccati_solver.hpp), the algorithm's fixed constants, and the
// block types every part of the method shares.
//
// The namespace is a macro so that a test can compile this implementation a second time (with
// EIGEN_RUNTIME_NO_MALLOC, see tests/solvers/test_riccati_no_malloc.cpp) into its own
// namespace without clashing with the library.
#include <Eigen/Core>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/riccati_solver.hpp"

#ifndef QUADMPC_RICCATI_NS
#define QUADMPC_RICCATI_NS riccati_internal
#endif

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

using InputSquare = Eigen::Matrix<double, kInputs, kInputs>;
using CrossMatrix = Eigen::Matrix<double, kInputs, kStates>;  ///< u-x blocks
using InputEqMatrix =
    Eigen::Matrix<double, kInputs, Eigen::Dynamic, 0, kInputs, ocp::kMaxEquality>;  ///< nu x ne
using NullMatrix =
    Eigen::Matrix<double, kInputs, Eigen::Dynamic, 0, kInputs, kInputs>;  ///< nu x (nu - ne)
using EqSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxEquality,
                               ocp::kMaxEquality>;  ///< ne x ne

/// Passes of iterative refinement on the condensed system after a corrector (see refine).
constexpr int kRefinementPasses = 3;
/// Iterations without a better iterate after which the loop stops ("no progress").
constexpr int kNoProgressIterations = 25;

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
