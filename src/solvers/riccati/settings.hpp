#pragma once
// Settings of the riccati interior point method: the common SolverSettings and the backend's
// RiccatiOptions (public, in riccati_solver.hpp), the algorithm's fixed constants, and the
// block types every part of the method shares.
//
// The namespace is a macro so that the implementation can be compiled once more for another
// model size (below) without clashing with the first copy.
#include <Eigen/Core>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/riccati_solver.hpp"

//
// The method is compiled once per model size: QUADMPC_RICCATI_NX (10, the paper model, by
// default) fixes the state dimension of every block, so the kernels keep their fixed sizes;
// CMakeLists.txt builds the full model's copy (12, namespace riccati_full).
#ifndef QUADMPC_RICCATI_NS
#define QUADMPC_RICCATI_NS riccati_internal
#endif
#ifndef QUADMPC_RICCATI_NX
#define QUADMPC_RICCATI_NX 10
#endif

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

/// This compilation's model size and its types (they shadow the paper aliases of types.hpp).
inline constexpr int kNx = QUADMPC_RICCATI_NX;
static_assert(kNx == kPaperStates || kNx == kFullStates);
inline constexpr int kStates = kNx;
using StateVector = ModelTypes<kNx>::StateVector;
using StateMatrix = ModelTypes<kNx>::StateMatrix;
using InputMatrix = ModelTypes<kNx>::InputMatrix;
using OcpQp = ocp::BasicOcpQp<kNx>;
using OcpSolution = ocp::BasicOcpSolution<kNx>;
using Stage = ocp::BasicStage<kNx>;
using TerminalSet = ocp::BasicTerminalSet<kNx>;
using GeneralStateMatrix = ocp::GeneralStateMatrixN<kNx>;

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
/// Warm start: the terminal multiplier never starts below this (iterate.cpp, initialize).
constexpr double kTerminalMultiplierFloor = 1e-8;

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
