// libFuzzer target: the sample handlers. The input is a CDR stream of up to 64 samples,
// each an octet (even: a RobotState, odd: a VelocityCommand) and the sample. States pass
// the robot's checks, then feed a follower (robot 1 tracking 0); commands pass the
// world's checks, then move robot 1 of a one-robot world. Whatever passes must leave
// every number finite.

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/controllers.hpp"
#include "core/follower.hpp"
#include "guard/sample_guard.hpp"
#include "sim_world/world.hpp"

namespace {

constexpr std::int64_t kNow = 1'000'000'000'000;  // the receive time of every sample [ns]

void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<char> bytes(data, data + size);
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer);
  twr::guard::StateGuard own_guard(1, {1.5, 0.3, 0.05, true, 50'000'000});
  twr::guard::StateGuard target_guard(0, {1.5, 0.3, 0.05, true, 50'000'000});
  twr::guard::CommandGuard cmd_guard(1);
  twr::core::Follower follower(
      twr::core::Tracker(twr::core::paper_controller("2c"), twr::core::TrackerOptions{}),
      twr::core::Spacing{});
  twr::sim::World world({{1, {0.0, 0.0, 0.0}, {}}}, 0.001);
  try {
    for (int i = 0; i < 64; ++i) {
      std::uint8_t kind = 0;
      cdr >> kind;
      if (kind % 2 == 0) {
        twr::RobotState s;
        s.deserialize(cdr);
        const bool target = kind % 4 == 0;
        twr::guard::StateGuard& g = target ? target_guard : own_guard;
        if (g.check(s, kNow).kind != twr::guard::Verdict::kNew) continue;
        require(std::isfinite(s.x()) && std::isfinite(s.y()) && std::isfinite(s.psi()) &&
                std::isfinite(s.u()) && std::isfinite(s.r()) && std::isfinite(s.sim_time()));
        if (target) {
          follower.observe_target({s.sim_time(), {s.x(), s.y(), s.psi()}, {s.u(), s.r()}});
        } else if (const auto step = follower.step({s.x(), s.y(), s.psi()})) {
          require(std::isfinite(step->command.u) && std::isfinite(step->command.r));
        }
      } else {
        twr::VelocityCommand c;
        c.deserialize(cdr);
        if (cmd_guard.check(c, kNow).kind != twr::guard::Verdict::kNew) continue;
        const std::optional<twr::core::Velocity> applied = twr::core::Velocity{c.u(), c.r()};
        world.step({&applied, 1});
        const auto& b = world.states().front();
        require(std::isfinite(b.pose.x) && std::isfinite(b.pose.y) && std::isfinite(b.pose.psi));
      }
    }
  } catch (const eprosima::fastcdr::exception::Exception&) {
    // The input ended inside a sample.
  }
  return 0;
}
