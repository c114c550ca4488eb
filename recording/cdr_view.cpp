#include "recording/cdr_view.hpp"

#include "mcap/byte_reader.hpp"

namespace twr::recording {

namespace {

// Reads the body after the encapsulation header, each primitive aligned to its size from
// the body's start; `ok` turns false past its end.
struct Body {
  mcap::ByteReader in;
  bool ok = true;
  static std::optional<Body> open(std::span<const std::uint8_t> cdr) {
    if (cdr.size() < 4 || cdr[0] != 0x00 || cdr[1] != 0x01) return std::nullopt;  // CDR_LE
    return Body{mcap::ByteReader{cdr.subspan(4)}};
  }
  template <class T>
  T get() {
    in.align(sizeof(T));
    if (!ok || !in.has(sizeof(T))) {
      ok = false;
      return T{};
    }
    return in.get<T>();
  }
};

}  // namespace

std::optional<StateView> decode_state(std::span<const std::uint8_t> cdr) {
  auto in = Body::open(cdr);
  if (!in) return std::nullopt;
  StateView s;
  s.id = in->get<std::uint32_t>();
  s.seq = in->get<std::uint64_t>();
  s.sim_time = in->get<double>();
  s.stamp_ns = in->get<std::int64_t>();
  s.x = in->get<double>();
  s.y = in->get<double>();
  s.psi = in->get<double>();
  s.u = in->get<double>();
  s.r = in->get<double>();
  if (!in->ok) return std::nullopt;
  return s;
}

std::optional<CommandView> decode_command(std::span<const std::uint8_t> cdr) {
  auto in = Body::open(cdr);
  if (!in) return std::nullopt;
  CommandView c;
  c.id = in->get<std::uint32_t>();
  c.seq = in->get<std::uint64_t>();
  c.state_seq = in->get<std::uint64_t>();
  c.state_stamp_ns = in->get<std::int64_t>();
  c.stamp_ns = in->get<std::int64_t>();
  c.u = in->get<double>();
  c.r = in->get<double>();
  c.mode = in->get<std::uint32_t>();
  c.has_error = in->get<std::uint8_t>() != 0;
  c.x_e = in->get<double>();
  c.y_e = in->get<double>();
  c.psi_e = in->get<double>();
  if (!in->ok) return std::nullopt;
  return c;
}

std::optional<RosterView> decode_roster(std::span<const std::uint8_t> cdr) {
  auto in = Body::open(cdr);
  if (!in) return std::nullopt;
  RosterView r;
  const std::uint32_t n = in->get<std::uint32_t>();
  if (n > 256) return std::nullopt;
  for (std::uint32_t i = 0; i < n && in->ok; ++i) {
    RosterView::Entry e;
    e.id = in->get<std::uint32_t>();
    e.role = in->get<std::uint32_t>();
    e.target = in->get<std::int32_t>();
    r.robots.push_back(e);
  }
  r.dt = in->get<double>();
  r.lockstep = in->get<std::uint8_t>() != 0;
  if (!in->ok) return std::nullopt;
  return r;
}

}  // namespace twr::recording
