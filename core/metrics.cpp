#include "core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace twr::core {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double settling_time(std::span<const double> t, std::span<const double> e, double band) {
  if (t.empty() || t.size() != e.size()) return kNaN;
  // Walk back from the end to the last sample outside the band.
  std::size_t i = e.size();
  while (i > 0 && std::abs(e[i - 1]) < band) --i;
  if (i == e.size()) return kNaN;  // the last sample is outside
  return i == 0 ? t.front() : t[i];
}

double overshoot(std::span<const double> e) {
  const auto first = std::find_if(e.begin(), e.end(), [](double v) { return v != 0.0; });
  if (first == e.end()) return 0.0;
  const double sign = *first > 0.0 ? 1.0 : -1.0;
  double worst = 0.0;
  for (double v : e) worst = std::max(worst, -sign * v);
  return worst;
}

double iae(std::span<const double> t, std::span<const double> e) {
  if (t.size() != e.size()) return kNaN;
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double h = t[i] - t[i - 1];
    const double a = e[i - 1];
    const double b = e[i];
    if (a * b >= 0.0) {
      sum += 0.5 * h * (std::abs(a) + std::abs(b));
    } else {  // two triangles meeting at the zero crossing
      sum += 0.5 * h * (a * a + b * b) / (std::abs(a) + std::abs(b));
    }
  }
  return sum;
}

double rms(std::span<const double> e) {
  if (e.empty()) return kNaN;
  double sum = 0.0;
  for (double v : e) sum += v * v;
  return std::sqrt(sum / static_cast<double>(e.size()));
}

double max_abs(std::span<const double> e) {
  if (e.empty()) return kNaN;
  double worst = 0.0;
  for (double v : e) worst = std::max(worst, std::abs(v));
  return worst;
}

ErrorMetrics error_metrics(std::span<const double> t, std::span<const double> e, double band) {
  return {settling_time(t, e, band),
          overshoot(e),
          iae(t, e),
          rms(e),
          max_abs(e),
          e.empty() ? kNaN : std::abs(e.back())};
}

}  // namespace twr::core
