#include "protocol/world_source.hpp"

#include <stdexcept>
#include <string>

namespace twr::protocol {

WorldSource::WorldSource(std::int64_t takeover_ns) : takeover_ns_(takeover_ns) {
  if (takeover_ns <= 0) {
    throw std::invalid_argument("WorldSource: takeover_ns must be > 0 (got " +
                                std::to_string(takeover_ns) + ")");
  }
}

void WorldSource::become(std::uint64_t participant, std::int64_t now_ns) noexcept {
  world_ = participant;
  candidate_.reset();
  heard_ns_ = now_ns;
}

WorldSource::Verdict WorldSource::on_roster(std::uint64_t participant, std::int64_t now_ns) {
  if (!world_) {
    become(participant, now_ns);
    return Verdict::kNewWorld;
  }
  if (*world_ == participant) {
    heard_ns_ = now_ns;
    candidate_.reset();  // the world speaks again: a kept roster of another is void
    return Verdict::kWorld;
  }
  if (silent(now_ns)) {
    become(participant, now_ns);
    return Verdict::kNewWorld;
  }
  candidate_ = participant;
  ++foreign_rosters_;
  last_foreign_ = participant;
  return Verdict::kForeign;
}

WorldSource::Verdict WorldSource::on_state(std::uint64_t participant, std::int64_t now_ns) {
  if (!world_) return Verdict::kUnknown;
  if (*world_ == participant) {
    heard_ns_ = now_ns;
    return Verdict::kWorld;
  }
  ++foreign_;
  last_foreign_ = participant;
  return Verdict::kForeign;
}

bool WorldSource::tick(std::int64_t now_ns) {
  if (!candidate_ || !silent(now_ns)) return false;
  become(*candidate_, now_ns);
  return true;
}

}  // namespace twr::protocol
