#pragma once
// The controller design computed once per distinct design and shared by the flights of one
// process (the in-process workers of `quadmpc sweep`): a Monte Carlo over seeds, forests and
// winds designs its DARE, LQR gain and observer gain once, and each flight adds only its own
// terminal level at its goal (design_controller(s, where, shared)).
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <variant>

#include "quadmpc/sim/controller_design.hpp"

namespace quadmpc::sim {

class DesignCache {
 public:
  /// Keeps the `capacity` most recently used shared designs (a sweep runs the flights of one
  /// variant one after the other, so a few suffice; memory does not grow with the flights).
  explicit DesignCache(std::size_t capacity = 16) : capacity_(capacity < 1 ? 1 : capacity) {}

  /// design_controller(s, where), with the shared part taken from the cache when a scenario of
  /// the same design_key was designed before. Safe to call from several threads: shared parts
  /// are computed one at a time under the cache's lock (SLICOT is Fortran with saved state and is
  /// not called concurrently); a design that throws is not kept, so each flight gets the error
  /// at its own key positions. NX must be the scenario's model_states(controller.model).
  template <int NX>
  BasicControllerDesign<NX> design(const Scenario& s, const KeyLocations& where = {});

  std::size_t computed() const;  ///< shared parts computed so far (distinct designs seen)
  std::size_t reused() const;    ///< designs that took their shared part from the cache

 private:
  using Shared = std::variant<std::shared_ptr<const BasicControllerDesign<kPaperStates>>,
                              std::shared_ptr<const BasicControllerDesign<kFullStates>>>;
  struct Entry {
    std::string key;
    Shared shared;
  };
  mutable std::mutex mutex_;
  std::list<Entry> entries_;  ///< most recently used first
  std::size_t capacity_;
  std::size_t computed_ = 0, reused_ = 0;
};

}  // namespace quadmpc::sim
