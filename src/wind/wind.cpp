#include "quadmpc/wind/wind.hpp"

namespace quadmpc::wind {

std::unique_ptr<WindModel> make_wind(const WindConfig& config, std::uint64_t) {
  switch (config.model) {
    case WindModelKind::kConstant: return std::make_unique<ConstantWind>(config.acceleration);
  }
  return std::make_unique<ConstantWind>(config.acceleration);
}

}  // namespace quadmpc::wind
