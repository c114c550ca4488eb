#pragma once
// Figures of merit of an error signal e(t) sampled at increasing times t.

#include <span>

namespace twr::core {

/// The first sample time from which |e| < band at every later sample [s]. Returns
/// t.front() when the signal starts inside and stays inside, and NaN when the last
/// sample is outside the band (it never settles within the record).
/// Preconditions: t.size() == e.size(), t increasing, band > 0; empty input gives NaN.
double settling_time(std::span<const double> t, std::span<const double> e, double band);

/// Largest excursion past zero, against the sign of the first non-zero sample:
/// max(-sign(e0) e(t)), or 0 when e never crosses zero [same unit as e].
double overshoot(std::span<const double> e);

/// Integral of |e| dt by the trapezoid rule (a sign change inside a step is split at its
/// zero crossing so the integral of |e| is exact for piecewise-linear e) [unit of e * s].
double iae(std::span<const double> t, std::span<const double> e);

/// Root mean square over the samples [unit of e]; NaN for empty input.
double rms(std::span<const double> e);

/// max |e| over the samples [unit of e]; NaN for empty input.
double max_abs(std::span<const double> e);

/// All of the above for one signal.
struct ErrorMetrics {
  double settling_time = 0.0;  ///< [s], band as given
  double overshoot = 0.0;
  double iae = 0.0;
  double rms = 0.0;
  double max_abs = 0.0;
  double final_abs = 0.0;  ///< |e| at the last sample
};

ErrorMetrics error_metrics(std::span<const double> t, std::span<const double> e, double band);

}  // namespace twr::core
