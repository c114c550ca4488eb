// wire.hpp: little-endian primitives of MCAP records (mcap library only).
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace twr::mcap::wire {

struct Out {
  std::vector<std::uint8_t> bytes;
  void uint(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u16(std::uint16_t v) { uint(v, 2); }
  void u32(std::uint32_t v) { uint(v, 4); }
  void u64(std::uint64_t v) { uint(v, 8); }
  void raw(std::span<const std::uint8_t> b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  // opcode, uint64 length, these bytes.
  std::vector<std::uint8_t> record(std::uint8_t opcode) const {
    Out r;
    r.u8(opcode);
    r.u64(bytes.size());
    r.raw(bytes);
    return std::move(r.bytes);
  }
};

// Reads a record's content; throws std::out_of_range("...") past its end.
struct In {
  std::span<const std::uint8_t> b;
  std::size_t pos = 0;
  void need(std::size_t n) const {
    if (b.size() - pos < n) throw std::out_of_range("record content too short");
  }
  std::uint64_t uint(int n) {
    need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[pos + i]) << (8 * i);
    pos += static_cast<std::size_t>(n);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() { return uint(8); }
  std::span<const std::uint8_t> raw(std::size_t n) {
    need(n);
    auto s = b.subspan(pos, n);
    pos += n;
    return s;
  }
  std::string str() {
    const std::uint32_t n = u32();
    auto s = raw(n);
    return std::string(s.begin(), s.end());
  }
  std::span<const std::uint8_t> rest() { return raw(b.size() - pos); }
};

}  // namespace twr::mcap::wire
