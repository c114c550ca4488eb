#include "guard/sample_guard.hpp"

#include <cmath>
#include <cstdio>

namespace twr::guard {
namespace {

bool finite(std::initializer_list<double> values) noexcept {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool future(std::int64_t stamp_ns, std::int64_t now_ns, bool check,
            std::int64_t tolerance_ns) noexcept {
  return check && stamp_ns > now_ns && stamp_ns - now_ns > tolerance_ns;
}

// The seq rule shared by both topics; `same` tells whether `s` equals the last accepted
// sample (stamps aside where a re-send carries a new one).
template <class T>
Verdict by_seq(std::optional<T>& last, const T& s, bool same) noexcept {
  if (last && s.seq() < last->seq()) return {Verdict::kDrop, twr::DROP_SEQ_BACKWARDS};
  if (last && s.seq() == last->seq()) {
    if (same) return {Verdict::kRepeat, twr::DROP_NON_FINITE};
    return {Verdict::kDrop, twr::DROP_SEQ_REPEATED};
  }
  last = s;
  return {};
}

}  // namespace

const char* reason_name(twr::DropReason reason) noexcept {
  switch (reason) {
    case twr::DROP_NON_FINITE:
      return "non-finite";
    case twr::DROP_OUT_OF_LIMITS:
      return "out of limits";
    case twr::DROP_WRONG_ID:
      return "wrong id";
    case twr::DROP_SEQ_REPEATED:
      return "seq repeated";
    case twr::DROP_SEQ_BACKWARDS:
      return "seq backwards";
    case twr::DROP_FUTURE_STAMP:
      return "future stamp";
    case twr::DROP_FOREIGN_WRITER:
      return "foreign writer";
  }
  return "?";
}

void DropCounts::add(twr::DropReason reason, std::uint64_t seq, std::uint64_t good_seq) noexcept {
  const auto i = static_cast<std::size_t>(reason);
  if (i < kReasons) ++by_reason[i];
  ++total;
  last_reason = reason;
  last_seq = seq;
  last_good_seq = good_seq;
}

DropCounts DropCounts::merged(const DropCounts& a, const DropCounts& b) noexcept {
  DropCounts out = b.total > 0 ? b : a;
  out.total = a.total + b.total;
  for (std::size_t i = 0; i < kReasons; ++i) out.by_reason[i] = a.by_reason[i] + b.by_reason[i];
  return out;
}

void to_idl(const DropCounts& c, const char* topic, twr::SampleDrops& out) {
  out.total(c.total);
  for (std::size_t i = 0; i < kReasons; ++i) out.by_reason()[i] = c.by_reason[i];
  out.last_reason(c.last_reason);
  if (c.total == 0) {
    out.last_detail("");
    return;
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s: %s, seq %llu (last good %llu)", topic,
                reason_name(c.last_reason), static_cast<unsigned long long>(c.last_seq),
                static_cast<unsigned long long>(c.last_good_seq));
  out.last_detail(buf);
}

namespace {

std::optional<twr::DropReason> fault(const twr::RobotState& s, std::uint32_t id,
                                     const StateLimits& l, std::int64_t now_ns) noexcept {
  if (!finite({s.sim_time(), s.x(), s.y(), s.psi(), s.u(), s.r()})) return twr::DROP_NON_FINITE;
  if (s.id() != id) return twr::DROP_WRONG_ID;
  const double wheel = std::abs(s.u()) + std::abs(s.r()) * l.track_width / 2.0;
  const bool known = std::isfinite(l.max_wheel_speed);
  if (s.sim_time() < 0.0 || s.sim_time() > kMaxSimTime || std::abs(s.x()) > kMaxPosition || std::abs(s.y()) > kMaxPosition ||
      std::abs(s.u()) > kMaxPlausibleSpeed || std::abs(s.r()) > kMaxPlausibleYawRate ||
      (known && wheel > l.max_wheel_speed * (1.0 + l.margin) + 1e-9)) {
    return twr::DROP_OUT_OF_LIMITS;
  }
  if (s.stamp_ns() < 0) return twr::DROP_OUT_OF_LIMITS;  // before CLOCK_MONOTONIC's zero
  if (future(s.stamp_ns(), now_ns, l.check_stamps, l.future_tolerance_ns))
    return twr::DROP_FUTURE_STAMP;
  return std::nullopt;
}

std::optional<twr::DropReason> fault(const twr::VelocityCommand& c, std::uint32_t id,
                                     const CommandLimits& l, std::int64_t now_ns) noexcept {
  if (!finite({c.u(), c.r()}) || (c.has_error() && !finite({c.x_e(), c.y_e(), c.psi_e()}))) {
    return twr::DROP_NON_FINITE;
  }
  if (c.id() != id) return twr::DROP_WRONG_ID;
  if (std::abs(c.u()) > l.max_speed || std::abs(c.r()) > l.max_yaw_rate ||
      (c.mode() != twr::TRACK && c.mode() != twr::BRAKE && c.mode() != twr::HOLD) || c.stamp_ns() < 0 ||
      c.state_stamp_ns() < 0) {
    return twr::DROP_OUT_OF_LIMITS;  // a stamp before CLOCK_MONOTONIC's zero is forged
  }
  if (future(c.stamp_ns(), now_ns, l.check_stamps, l.future_tolerance_ns) ||
      future(c.state_stamp_ns(), now_ns, l.check_stamps, l.future_tolerance_ns)) {
    return twr::DROP_FUTURE_STAMP;
  }
  return std::nullopt;
}

// A re-sent state carries a new stamp; a re-sent command is the same sample.
bool same(const twr::RobotState& s, const twr::RobotState& last) noexcept {
  twr::RobotState restamped = s;
  restamped.stamp_ns(last.stamp_ns());
  return restamped == last;
}
bool same(const twr::VelocityCommand& c, const twr::VelocityCommand& last) noexcept {
  return c == last;
}

}  // namespace

template <class Sample, class Limits>
Verdict SampleGuard<Sample, Limits>::check(const Sample& s, std::int64_t now_ns) noexcept {
  Verdict v{Verdict::kDrop, twr::DROP_NON_FINITE};
  if (const auto reason = fault(s, id_, limits_, now_ns)) {
    v.reason = *reason;
  } else {
    v = by_seq(last_, s, last_ && same(s, *last_));
  }
  if (v.kind == Verdict::kDrop) drops_.add(v.reason, s.seq(), last_ ? last_->seq() : 0);
  return v;
}

template <class Sample, class Limits>
Verdict SampleGuard<Sample, Limits>::check_fields(const Sample& s, std::int64_t now_ns) noexcept {
  if (const auto reason = fault(s, id_, limits_, now_ns)) {
    drops_.add(*reason, s.seq(), 0);
    return {Verdict::kDrop, *reason};
  }
  return {};
}

template class SampleGuard<twr::RobotState, StateLimits>;
template class SampleGuard<twr::VelocityCommand, CommandLimits>;

}  // namespace twr::guard
