// Mathematical constants, defined once.
#pragma once
#include <numbers>

namespace coray {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace coray
