// The recorded half of the QP library (issue "Speed"): QPs posed by the controller in real
// closed-loop runs of every shipped scenario, each solved by both backends from the warm start
// the loop gave it (and by riccati from cold). Each answer must pass the backend-independent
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

constexpr int kPerScenario = 20;          // 6 shipped scenarios -> 120 QPs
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

void expect_kkt(const ocp::OcpQp& qp, const ocp::OcpSolution& sol, const std::string& what) {
  const double scale = test::residual_scale(qp, sol);
  const ocp::KktResiduals r = ocp::kkt_residuals(qp, sol);
  EXPECT_LE(r.stationarity, kRelativeKktTol * scale) << what;
  EXPECT_LE(r.primal, kRelativeKktTol * scale) << what;
  EXPECT_LE(r.dual, kRelativeKktTol * scale) << what;
  EXPECT_LE(r.complementarity, kRelativeKktTol * scale) << what;
}

TEST(RecordedQps, BothBackendsSolveAndAgreeOnTheFirstInput) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 6u);
  SolverSettings riccati_settings;  // the loop's settings (tolerance 1e-8)
  SolverSettings ipopt_settings;
  ipopt_settings.tolerance = 1e-10;  // the reference
  auto riccati = make_solver(SolverKind::kRiccati, riccati_settings);
  auto ipopt = make_solver(SolverKind::kIpopt, ipopt_settings);
  int total = 0, stage2 = 0, with_rows = 0, terminal = 0, warm = 0;
  double worst_u0 = 0.0;
  for (const auto& file : files) {
    const Scenario s = load_scenario_file(file, {});
    const sim::ControllerDesign design = sim::design_controller(s);
    const auto qps = sim::record_qps(s, design, kPerScenario);
    ASSERT_EQ(static_cast<int>(qps.size()), kPerScenario) << file;
    for (const auto& rec : qps) {
      const std::string what = std::filesystem::path(file).filename().string() + " step " +
                               std::to_string(rec.step) + " (stage " + std::to_string(rec.stage) + ")";
      const ocp::OcpSolution* ws = rec.warm_start ? &*rec.warm_start : nullptr;
      ocp::OcpSolution r_sol, r_cold, i_sol;
      const SolveResult rr = riccati->solve(rec.qp, ws, r_sol);
      const SolveResult rc = riccati->solve(rec.qp, nullptr, r_cold);
      const SolveResult ri = ipopt->solve(rec.qp, ws, i_sol);
      ASSERT_EQ(rr.status, SolveStatus::kSolved) << what << ": " << rr.detail;
      ASSERT_EQ(rc.status, SolveStatus::kSolved) << what << " (cold): " << rc.detail;
      ASSERT_EQ(ri.status, SolveStatus::kSolved) << what << ": " << ri.detail;
      expect_kkt(rec.qp, r_sol, what + " riccati");
      expect_kkt(rec.qp, r_cold, what + " riccati cold");
      expect_kkt(rec.qp, i_sol, what + " ipopt");
      const double scale = std::max(1.0, i_sol.u[0].lpNorm<Eigen::Infinity>());
      const double d = (r_sol.u[0] - i_sol.u[0]).lpNorm<Eigen::Infinity>() / scale;
      const double dc = (r_cold.u[0] - i_sol.u[0]).lpNorm<Eigen::Infinity>() / scale;
      EXPECT_LE(d, kU0Tol) << what << "\nriccati u0 " << r_sol.u[0].transpose()
                           << "\nipopt   u0 " << i_sol.u[0].transpose();
      EXPECT_LE(dc, kU0Tol) << what << " (cold)";
      worst_u0 = std::max({worst_u0, d, dc});
      ++total;
      stage2 += rec.stage == 2;
      terminal += rec.qp.terminal.active;
      warm += ws != nullptr;
      for (const auto& st : rec.qp.stages) {
        if (st.num_general() > 0) {
          ++with_rows;
          break;
        }
      }
    }
  }
  // The recorded set must cover what the library is for, not just hover.
  EXPECT_GE(total, 100);
  EXPECT_GE(stage2, 10);
  EXPECT_GE(terminal, 10);
  EXPECT_GE(with_rows, 50);
  EXPECT_GE(warm, 50);
  std::printf("  %d recorded QPs (%d stage 2, %d with the terminal set, %d with halfplanes, %d warm):"
              " largest relative u0 difference %.2e\n",
              total, stage2, terminal, with_rows, warm, worst_u0);
}

}  // namespace
}  // namespace quadmpc::solvers
