#include "core/impairment.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {

void Impairment::validate() const {
  std::ostringstream msg;
  if (!std::isfinite(delay_s) || delay_s < 0.0) {
    msg << "delay must be finite and >= 0 s (got " << delay_s << ")";
  } else if (!std::isfinite(jitter_s) || jitter_s < 0.0) {
    msg << "jitter must be finite and >= 0 s (got " << jitter_s << ")";
  } else if (!(loss >= 0.0 && loss < 1.0)) {
    msg << "loss must be in [0, 1) (got " << loss << ")";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

std::uint64_t SplitMix64::next() noexcept {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double NormalDeviates::next() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * rng_.uniform() - 1.0;
    v = 2.0 * rng_.uniform() - 1.0;
    s = u * u + v * v;
  } while (!(s > 0.0 && s < 1.0));
  const double m = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * m;
  has_spare_ = true;
  return u * m;
}

Posture predict(const Posture& pose, const Velocity& velocity, double age) {
  if (!(age > 0.0)) return pose;
  return integrate_exact(pose, velocity, age);
}

}  // namespace twr::core
