#pragma once
// Internal: the figures and formatting both benches use (bench.cpp, bench_nmpc.cpp).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "quadmpc/app/bench.hpp"
#include "quadmpc/common/statistics.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::app::bench_detail {

/// Median, p95, mean and largest of per-item times [us] (zeros when empty).
inline TimingStats stats(const std::vector<double>& per_qp_us) {
  TimingStats t;
  if (per_qp_us.empty()) return t;
  t.median_us = percentile(per_qp_us, 0.5);
  t.p95_us = percentile(per_qp_us, 0.95);
  double sum = 0.0;
  for (double v : per_qp_us) sum += v;
  t.mean_us = sum / static_cast<double>(per_qp_us.size());
  t.max_us = *std::max_element(per_qp_us.begin(), per_qp_us.end());
  return t;
}

/// Median, p95 and largest iteration count (zeros when empty).
inline IterationStats iteration_stats(const std::vector<double>& its) {
  IterationStats out;
  if (its.empty()) return out;
  out.median = percentile(its, 0.5);
  out.p95 = percentile(its, 0.95);
  out.max = static_cast<int>(*std::max_element(its.begin(), its.end()));
  return out;
}

/// The error of a solve that did not start, else its status.
inline std::string status_text(const solvers::SolveResult& r) {
  return std::string(r.error != solvers::SolveError::kNone ? solvers::to_string(r.error)
                                                           : solvers::to_string(r.status));
}

/// printf of one number.
inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace quadmpc::app::bench_detail
