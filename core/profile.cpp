#include "core/profile.hpp"

namespace twr::core {

Velocity paper_profile(double t) {
  if (!(t >= 0.0 && t < kPaperDuration)) return {0.0, 0.0};  // also catches NaN
  return {1.0, t < kPi ? 1.0 : -1.0};                          // eq. (32)
}

}  // namespace twr::core
