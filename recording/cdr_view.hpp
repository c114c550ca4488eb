// cdr_view.hpp: the recorded CDR of the types a plot needs, decoded by hand from the
// layout idl/twr.idl gives them (no Fast DDS): XCDR1 little-endian, the 4-byte
// encapsulation header 00 01 00 00, each primitive aligned to its size from the body's
// start. A decoder returns nullopt for bytes that are not such a sample.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace twr::recording {

struct StateView {
  std::uint32_t id = 0;
  std::uint64_t seq = 0;
  double sim_time = 0;
  std::int64_t stamp_ns = 0;
  double x = 0, y = 0, psi = 0, u = 0, r = 0;
};

struct CommandView {
  std::uint32_t id = 0;
  std::uint64_t seq = 0, state_seq = 0;
  std::int64_t state_stamp_ns = 0, stamp_ns = 0;
  double u = 0, r = 0;
  std::uint32_t mode = 0;
  bool has_error = false;
  double x_e = 0, y_e = 0, psi_e = 0;
};

struct RosterView {
  struct Entry {
    std::uint32_t id = 0;
    std::uint32_t role = 0;
    std::int32_t target = -1;
  };
  std::vector<Entry> robots;
  double dt = 0;
  bool lockstep = false;
};

std::optional<StateView> decode_state(std::span<const std::uint8_t> cdr);
std::optional<CommandView> decode_command(std::span<const std::uint8_t> cdr);
std::optional<RosterView> decode_roster(std::span<const std::uint8_t> cdr);

}  // namespace twr::recording
