#pragma once
// How the continuous hover model becomes the controller's discrete model (controller.discretization).
#include "quadmpc/common/fields.hpp"

namespace quadmpc {

enum class Discretization { kEuler, kZoh };

template <>
struct EnumNames<Discretization> {
  static constexpr std::array<std::pair<std::string_view, Discretization>, 2> kNames{
      {{"euler", Discretization::kEuler}, {"zoh", Discretization::kZoh}}};
};

}  // namespace quadmpc
