// byte_reader.hpp: little-endian values read from a byte span, whatever the host's byte
// order: the MCAP records' fields (wire.hpp) and the recorded CDR samples
// (recording/cdr_view.cpp) are both read with it.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace twr::mcap {

struct ByteReader {
  std::span<const std::uint8_t> b;
  std::size_t pos = 0;

  /// Whether `n` more bytes follow `pos`.
  bool has(std::size_t n) const noexcept { return pos <= b.size() && b.size() - pos >= n; }
  /// Throws std::out_of_range("record content too short") unless `n` more bytes follow.
  void need(std::size_t n) const {
    if (!has(n)) throw std::out_of_range("record content too short");
  }
  /// Moves `pos` up to the next multiple of `n` (CDR aligns each primitive to its size).
  void align(std::size_t n) noexcept { pos = (pos + n - 1) / n * n; }

  /// An unsigned integer of `n` (1..8) little-endian bytes.
  std::uint64_t uint(std::size_t n) {
    need(n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[pos + i]) << (8 * i);
    pos += n;
    return v;
  }
  /// An integer or floating-point value of sizeof(T) little-endian bytes.
  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
    using U = std::conditional_t<
        sizeof(T) == 1, std::uint8_t,
        std::conditional_t<sizeof(T) == 2, std::uint16_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    static_assert(sizeof(U) == sizeof(T));
    return std::bit_cast<T>(static_cast<U>(uint(sizeof(T))));
  }
  std::uint8_t u8() { return get<std::uint8_t>(); }
  std::uint16_t u16() { return get<std::uint16_t>(); }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }

  std::span<const std::uint8_t> raw(std::size_t n) {
    need(n);
    auto s = b.subspan(pos, n);
    pos += n;
    return s;
  }
  /// A uint32 length, then that many bytes.
  std::string str() {
    const std::uint32_t n = u32();
    auto s = raw(n);
    return std::string(s.begin(), s.end());
  }
  std::span<const std::uint8_t> rest() { return raw(b.size() - pos); }
};

}  // namespace twr::mcap
