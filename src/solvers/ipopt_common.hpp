#pragma once
// Internal: what the Ipopt backends share (the QP backend, ipopt_solver.cpp, defines these; the
// NLP solver, ipopt_nlp.cpp, uses them): Ipopt's return codes as SolveStatus and as text, and
// the process-wide lock around everything that can reach MUMPS.
#include <mutex>

#include <IpReturnCodes.hpp>

#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::solvers::internal {

/// The enumerator's name ("Solve_Succeeded", ...).
const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s);
/// Solved (also to Ipopt's acceptable level), iteration limit, infeasible, else numerical error.
SolveStatus map_status(Ipopt::ApplicationReturnStatus s);
/// Held around every call that can reach MUMPS (OptimizeTNLP, destroying an application): see
/// its definition in ipopt_solver.cpp for why.
std::mutex& mumps_mutex();

}  // namespace quadmpc::solvers::internal
