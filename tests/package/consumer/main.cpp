// Uses twr::core from its installed package: one exact unicycle step and one body-frame
// error. Prints them; exits 0 when they are right.
#include <cmath>
#include <cstdio>

#include "core/posture.hpp"
#include "core/unicycle.hpp"

int main() {
  const twr::core::Posture start{0.0, 0.0, 0.0};
  const twr::core::Posture end = twr::core::integrate_exact(start, {1.0, 0.0}, 2.0);
  const twr::core::PostureError e = twr::core::body_frame_error(start, end);
  std::printf("x %.6f y %.6f x_e %.6f\n", end.x, end.y, e.x_e);
  return std::abs(end.x - 2.0) < 1e-12 && std::abs(e.x_e - 2.0) < 1e-12 ? 0 : 1;
}
