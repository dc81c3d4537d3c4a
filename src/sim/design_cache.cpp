#include "quadmpc/sim/design_cache.hpp"

namespace quadmpc::sim {

template <int NX>
BasicControllerDesign<NX> DesignCache::design(const Scenario& s, const KeyLocations& where) {
  using Ptr = std::shared_ptr<const BasicControllerDesign<NX>>;
  const std::string key = design_key(s);
  Ptr shared;
  {
    const std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->key != key) continue;
      if (const Ptr* p = std::get_if<Ptr>(&it->shared)) {  // the key holds controller.model: always true
        shared = *p;
        entries_.splice(entries_.begin(), entries_, it);
        ++reused_;
      }
      break;
    }
    if (!shared) {
      shared = std::make_shared<const BasicControllerDesign<NX>>(shared_design<NX>(s, where));  // may throw: nothing kept
      entries_.push_front({key, shared});
      if (entries_.size() > capacity_) entries_.pop_back();
      ++computed_;
    }
  }
  return design_controller<NX>(s, where, *shared);  // the flight's own part, outside the lock
}

std::size_t DesignCache::computed() const {
  const std::lock_guard lock(mutex_);
  return computed_;
}

std::size_t DesignCache::reused() const {
  const std::lock_guard lock(mutex_);
  return reused_;
}

template BasicControllerDesign<kPaperStates> DesignCache::design<kPaperStates>(const Scenario&, const KeyLocations&);
template BasicControllerDesign<kFullStates> DesignCache::design<kFullStates>(const Scenario&, const KeyLocations&);

}  // namespace quadmpc::sim
