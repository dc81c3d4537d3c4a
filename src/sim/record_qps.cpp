#include "quadmpc/sim/record_qps.hpp"

#include <algorithm>
#include <cmath>

#include "quadmpc/sim/closed_loop.hpp"

namespace quadmpc::sim {

std::vector<RecordedQp> record_qps(const Scenario& s, const ControllerDesign& design, int count) {
  const int steps = static_cast<int>(s.control_steps());
  count = std::max(1, std::min(count, steps));
  // Steps to keep: round(i (steps - 1) / (count - 1)), i = 0..count-1 (distinct for count <= steps).
  std::vector<int> wanted(static_cast<std::size_t>(count), 0);
  for (int i = 0; i < count; ++i) {
    wanted[static_cast<std::size_t>(i)] =
        count == 1 ? 0
                   : static_cast<int>(std::lround(static_cast<double>(i) * (steps - 1) / (count - 1)));
  }
  std::vector<RecordedQp> out;
  out.reserve(wanted.size());
  std::size_t next = 0;
  int k = 0;
  run_closed_loop(s, design, [&](const LogRow& row, const mpc::Controller& c) {
    if (next < wanted.size() && wanted[next] == k && c.last_qp() != nullptr) {
      RecordedQp r;
      r.step = k;
      r.stage = row.stage;
      r.qp = *c.last_qp();
      // A relaxed terminal set was solved again from cold: no warm start for that problem.
      if (!row.terminal_relaxed && c.last_qp_warm_start() != nullptr) r.warm_start = *c.last_qp_warm_start();
      out.push_back(std::move(r));
      ++next;
    }
    ++k;
  });
  return out;
}

}  // namespace quadmpc::sim
