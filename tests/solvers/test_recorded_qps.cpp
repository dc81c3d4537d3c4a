// The recorded half of the QP library (issue "Speed"): QPs posed by the controller in real
// closed-loop runs of every shipped scenario, each flown with the design of its
// controller.model, each QP solved by both backends from the warm start the loop gave it (and
// by riccati from cold). Each answer must pass the backend-independent
// KKT check, and the two backends must agree on the first input to a relative 1e-5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "quadmpc/sim/record_qps.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/qp_examples.hpp"

namespace quadmpc::solvers {
namespace {

constexpr int kPerScenario = 20;          // per shipped scenario
constexpr double kRelativeKktTol = 1e-7;  // relative to test::residual_scale, as the library
constexpr double kU0Tol = 1e-5;           // relative to max(1, |u0_ipopt|_inf)

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(QUADMPC_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

template <int NX>
void expect_kkt(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>& sol, const std::string& what) {
  const double scale = test::residual_scale(qp, sol);
  const ocp::KktResiduals r = ocp::kkt_residuals(qp, sol);
  EXPECT_LE(r.stationarity, kRelativeKktTol * scale) << what;
  EXPECT_LE(r.primal, kRelativeKktTol * scale) << what;
  EXPECT_LE(r.dual, kRelativeKktTol * scale) << what;
  EXPECT_LE(r.complementarity, kRelativeKktTol * scale) << what;
}

/// What the recorded QPs of all scenarios cover, and the largest u0 difference seen.
struct Coverage {
  int total = 0, stage2 = 0, with_rows = 0, terminal = 0, warm = 0;
  double worst_u0 = 0.0;
};

/// Records file's QPs with its own design (controller.model) and checks each with both backends.
template <int NX>
void check_scenario(const std::string& file, const Scenario& s, Coverage& c) {
  SolverSettings riccati_settings;  // the loop's settings (tolerance 1e-8)
  SolverSettings ipopt_settings;
  ipopt_settings.tolerance = 1e-10;  // the reference
  auto riccati = make_solver<NX>(SolverKind::kRiccati, riccati_settings);
  auto ipopt = make_solver<NX>(SolverKind::kIpopt, ipopt_settings);
  const auto qps = sim::record_qps(s, sim::design_controller<NX>(s), kPerScenario);
  ASSERT_EQ(static_cast<int>(qps.size()), kPerScenario) << file;
  for (const auto& rec : qps) {
    const std::string what = std::filesystem::path(file).filename().string() + " step " +
                             std::to_string(rec.step) + " (stage " + std::to_string(rec.stage) + ")";
    const ocp::BasicOcpSolution<NX>* ws = rec.warm_start ? &*rec.warm_start : nullptr;
    ocp::BasicOcpSolution<NX> r_sol, r_cold, i_sol;
    const SolveResult rr = riccati->solve(rec.qp, ws, r_sol);
    const SolveResult rc = riccati->solve(rec.qp, nullptr, r_cold);
    const SolveResult ri = ipopt->solve(rec.qp, ws, i_sol);
    ASSERT_EQ(rr.status, SolveStatus::kSolved) << what << ": " << rr.detail;
    ASSERT_EQ(rc.status, SolveStatus::kSolved) << what << " (cold): " << rc.detail;
    ASSERT_EQ(ri.status, SolveStatus::kSolved) << what << ": " << ri.detail;
    expect_kkt(rec.qp, r_sol, what + " riccati");
    expect_kkt(rec.qp, r_cold, what + " riccati cold");
    expect_kkt(rec.qp, i_sol, what + " ipopt");
    const double scale = std::max(1.0, i_sol.u[0].template lpNorm<Eigen::Infinity>());
    const double d = (r_sol.u[0] - i_sol.u[0]).template lpNorm<Eigen::Infinity>() / scale;
    const double dc = (r_cold.u[0] - i_sol.u[0]).template lpNorm<Eigen::Infinity>() / scale;
    EXPECT_LE(d, kU0Tol) << what << "\nriccati u0 " << r_sol.u[0].transpose()
                         << "\nipopt   u0 " << i_sol.u[0].transpose();
    EXPECT_LE(dc, kU0Tol) << what << " (cold)";
    c.worst_u0 = std::max({c.worst_u0, d, dc});
    ++c.total;
    c.stage2 += rec.stage == 2;
    c.terminal += rec.qp.terminal.active;
    c.warm += ws != nullptr;
    for (const auto& st : rec.qp.stages) {
      if (st.num_general() > 0) {
        ++c.with_rows;
        break;
      }
    }
  }
}

TEST(RecordedQps, BothBackendsSolveAndAgreeOnTheFirstInput) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 6u);
  Coverage c;
  for (const auto& file : files) {
    const Scenario s = load_scenario_file(file, {});
    sim::visit_model(s.controller.model, [&](auto nx) { check_scenario<nx()>(file, s, c); });
  }
  // The recorded set must cover what the library is for, not just hover.
  EXPECT_GE(c.total, 100);
  EXPECT_GE(c.stage2, 10);
  EXPECT_GE(c.terminal, 10);
  EXPECT_GE(c.with_rows, 50);
  EXPECT_GE(c.warm, 50);
  std::printf("  %d recorded QPs (%d stage 2, %d with the terminal set, %d with halfplanes, %d warm):"
              " largest relative u0 difference %.2e\n",
              c.total, c.stage2, c.terminal, c.with_rows, c.warm, c.worst_u0);
}

}  // namespace
}  // namespace quadmpc::solvers
