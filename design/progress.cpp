#include "design/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace twr::design {

bool is_terminal(std::FILE* stream) { return ::isatty(::fileno(stream)) == 1; }

ProgressMeter::ProgressMeter(std::string label, std::string unit, bool enabled, std::FILE* out)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      enabled_(enabled),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

void ProgressMeter::update(std::size_t done, std::size_t total) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double percent =
      total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  std::fprintf(out_, "\r%s: %5.1f%% (%zu/%zu %s, %.0f %s/s", label_.c_str(), percent, done, total,
               unit_.c_str(), rate, unit_.c_str());
  if (rate > 0.0 && done < total) {
    std::fprintf(out_, ", ETA %.0f s)   ", std::ceil(static_cast<double>(total - done) / rate));
  } else {
    std::fputs(")             ", out_);
  }
  std::fflush(out_);
  drawn_ = true;
}

void ProgressMeter::finish() {
  if (!drawn_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(out_, " %.1f s\n", elapsed);
  drawn_ = false;
}

ProgressMeter::~ProgressMeter() { finish(); }

}  // namespace twr::design
