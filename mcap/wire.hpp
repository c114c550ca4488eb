// wire.hpp: little-endian primitives of MCAP records (mcap library only).
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mcap/byte_reader.hpp"

namespace twr::mcap::wire {

// Writes a record's content. put() writes each field by its type, as the MCAP spec lays
// it out: an unsigned integer in its own width, a string as uint32 length and bytes, a map
// or list as uint32 byte length and entries; bytes as they are.
struct Out {
  std::vector<std::uint8_t> bytes;
  void uint(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void put(std::uint8_t v) { bytes.push_back(v); }
  void put(std::uint16_t v) { uint(v, 2); }
  void put(std::uint32_t v) { uint(v, 4); }
  void put(std::uint64_t v) { uint(v, 8); }
  void put(std::span<const std::uint8_t> b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
  void put(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  void put(const std::string& s) { put(std::string_view(s)); }
  void put(const std::map<std::string, std::string>& m) {
    Out entries;
    for (const auto& [k, v] : m) entries.put(k, v);
    put(static_cast<std::uint32_t>(entries.bytes.size()));
    put(entries.bytes);
  }
  // An MCAP map<uint16, uint64> (read_id_map).
  void put(const std::map<std::uint16_t, std::uint64_t>& m) {
    put(static_cast<std::uint32_t>(m.size() * 10));
    for (const auto& [id, v] : m) put(id, v);
  }
  void put(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& pairs) {
    put(static_cast<std::uint32_t>(pairs.size() * 16));
    for (const auto& [a, b] : pairs) put(a, b);
  }
  template <class A, class B, class... More>
  void put(const A& a, const B& b, const More&... more) {
    put(a);
    put(b);
    (put(more), ...);
  }
  // opcode, uint64 length, these bytes.
  std::vector<std::uint8_t> record(std::uint8_t opcode) const {
    Out r;
    r.put(opcode, static_cast<std::uint64_t>(bytes.size()), std::span<const std::uint8_t>(bytes));
    return std::move(r.bytes);
  }
};

// A whole record: `opcode`, then its fields as Out::put writes them.
template <class... Fields>
std::vector<std::uint8_t> record(std::uint8_t opcode, const Fields&... fields) {
  Out o;
  (o.put(fields), ...);
  return o.record(opcode);
}

// Reads a record's content; throws std::out_of_range("...") past its end.
using In = ByteReader;

// Reads each field by its type, as Out::put writes it.
inline void read(In& in, std::uint8_t& v) { v = in.u8(); }
inline void read(In& in, std::uint16_t& v) { v = in.u16(); }
inline void read(In& in, std::uint32_t& v) { v = in.u32(); }
inline void read(In& in, std::uint64_t& v) { v = in.u64(); }
inline void read(In& in, std::string& v) { v = in.str(); }
// An MCAP map<uint16, uint64> (a uint32 byte length, then the key and value of each entry):
// the chunk index's message index offsets, the statistics' message counts per channel.
inline void read(In& in, std::map<std::uint16_t, std::uint64_t>& m) {
  In entries{in.raw(in.u32())};
  while (entries.pos < entries.b.size()) {
    const std::uint16_t id = entries.u16();
    m[id] = entries.u64();
  }
}
inline void read(In& in, std::map<std::string, std::string>& m) {
  In entries{in.raw(in.u32())};
  while (entries.pos < entries.b.size()) {
    std::string k = entries.str();
    m[k] = entries.str();
  }
}
template <class... Fields>
void read_fields(In& in, Fields&... fields) {
  (read(in, fields), ...);
}

}  // namespace twr::mcap::wire
