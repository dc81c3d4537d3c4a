#include "quadmpc/sim/record_qps.hpp"

#include <algorithm>
#include <cmath>

#include "quadmpc/sim/closed_loop.hpp"

namespace quadmpc::sim {

template <int NX>
std::vector<BasicRecordedQp<NX>> record_qps(const Scenario& s, const BasicControllerDesign<NX>& design, int count) {
  const int steps = static_cast<int>(s.control_steps());
  count = std::max(1, std::min(count, steps));
  // Steps to keep: round(i (steps - 1) / (count - 1)), i = 0..count-1 (distinct for count <= steps).
  std::vector<int> wanted(static_cast<std::size_t>(count), 0);
  for (int i = 0; i < count; ++i) {
    wanted[static_cast<std::size_t>(i)] =
        count == 1 ? 0
                   : static_cast<int>(std::lround(static_cast<double>(i) * (steps - 1) / (count - 1)));
  }
  std::vector<BasicRecordedQp<NX>> out;
  out.reserve(wanted.size());
  std::size_t next = 0;
  int k = 0, previous_stage = 1;
  run_closed_loop(s, design, [&](const LogRow& row, const mpc::BasicController<NX>& c) {
    const bool stage_switch = row.stage == 2 && previous_stage != 2;
    previous_stage = row.stage;
    if (next < wanted.size() && wanted[next] == k && c.last_qp() != nullptr) {
      BasicRecordedQp<NX> r;
      r.step = k;
      r.stage = row.stage;
      r.stage_switch = stage_switch;
      r.terminal_relaxed = row.terminal_relaxed;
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

template std::vector<BasicRecordedQp<kPaperStates>> record_qps(const Scenario&, const BasicControllerDesign<kPaperStates>&, int);
template std::vector<BasicRecordedQp<kFullStates>> record_qps(const Scenario&, const BasicControllerDesign<kFullStates>&, int);

}  // namespace quadmpc::sim
