#include "core/controllers.hpp"

#include <array>
#include <sstream>
#include <stdexcept>

namespace twr::core {
namespace {

constexpr std::array<std::string_view, 9> kNames{"1a", "1b", "1c", "2a", "2b",
                                                 "2c", "3a", "3b", "3c"};

}  // namespace

std::span<const std::string_view> paper_controller_names() { return kNames; }

ControllerSpec paper_controller(std::string_view name) {
  // Table I: tau by the letter, zeta by the digit, omega_n = 10 rad/s, u_b = 1 m/s.
  // Table II: (c0, c1, c2) by the letter.
  if (name.size() == 2) {
    const char set = name[0];
    const int letter = name[1] - 'a';
    if ((set == '1' || set == '2') && letter >= 0 && letter < 3) {
      constexpr std::array<double, 3> kTau{1.0, 0.2, 0.1};
      return {std::string(name), PoleSpec{kTau[letter], set == '1' ? 0.2 : 0.7, 10.0, 1.0}};
    }
    if (set == '3' && letter >= 0 && letter < 3) {
      constexpr std::array<GasGains, 3> kGas{GasGains{10.0, 5.0, 5.0}, GasGains{30.0, 15.0, 10.0},
                                             GasGains{50.0, 20.0, 10.0}};
      return {std::string(name), kGas[letter]};
    }
  }
  std::ostringstream msg;
  msg << "unknown controller '" << name << "' (valid:";
  for (auto n : kNames) msg << ' ' << n;
  msg << ")";
  throw std::invalid_argument(msg.str());
}

namespace {

std::variant<LasTracker, GasTracker> make_law(const ControllerSpec& spec,
                                              const TrackerOptions& options) {
  if (const auto* poles = std::get_if<PoleSpec>(&spec.law)) {
    return LasTracker(LasConfig{*poles, options.schedule, options.u_floor, options.envelope});
  }
  return GasTracker(GasConfig{std::get<GasGains>(spec.law), options.envelope});
}

}  // namespace

Tracker::Tracker(const ControllerSpec& spec, const TrackerOptions& options)
    : name_(spec.name), law_(make_law(spec, options)) {}

std::optional<Velocity> Tracker::command(const PostureError& e,
                                         const Velocity& ref) const noexcept {
  return std::visit([&](const auto& law) { return law.command(e, ref); }, law_);
}

std::string Tracker::describe() const {
  std::ostringstream out;
  out << name_ << ": ";
  if (const auto* las = std::get_if<LasTracker>(&law_)) {
    const LasGains& k = las->design().gains;
    const PoleSpec& p = las->config().poles;
    out << "LAS tau=" << p.tau << " zeta=" << p.zeta << " omega_n=" << p.omega_n
        << " u_design=" << p.u_design << " -> k11=" << k.k11 << " k22=" << k.k22
        << " k23=" << k.k23
        << (las->config().schedule == GainSchedule::kFixed ? " (fixed)" : " (scheduled)");
  } else {
    const GasGains& c = std::get<GasTracker>(law_).config().gains;
    out << "GAS c0=" << c.c0 << " c1=" << c.c1 << " c2=" << c.c2;
  }
  return out.str();
}

}  // namespace twr::core
