// records.cpp: CRC-32, compression and the record encoders of mcap.hpp.
#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <stdexcept>

#include "mcap/mcap.hpp"
#include "mcap/wire.hpp"

namespace twr::mcap {

std::optional<Compression> parse_compression(std::string_view name) {
  if (name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return std::nullopt;
}

std::string_view compression_field(Compression c) {
  switch (c) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

namespace {
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();
}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
  std::uint32_t c = ~crc;
  for (std::uint8_t b : data) c = kCrcTable[(c ^ b) & 0xFFU] ^ (c >> 8);
  return ~c;
}

Bytes compress(Compression c, std::span<const std::uint8_t> data) {
  switch (c) {
    case Compression::kNone:
      return Bytes(data.begin(), data.end());
    case Compression::kZstd: {
      Bytes out(ZSTD_compressBound(data.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), data.data(), data.size(), 1);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return out;
    }
    case Compression::kLz4: {
      Bytes out(LZ4F_compressFrameBound(data.size(), nullptr));
      const std::size_t n =
          LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), nullptr);
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return out;
    }
  }
  return {};
}

namespace {
// The most bytes one byte of compressed data can give: a zstd RLE block of 128 KiB takes 4
// bytes (the block header and the byte); an lz4 sequence's match grows by 255 bytes per
// byte.
constexpr std::uint64_t kZstdMaxRatio = 32768;
constexpr std::uint64_t kLz4MaxRatio = 256;

// Throws unless `size` is a size that `compressed` bytes of `field` can give, before
// anything is allocated for it.
void check_size(std::string_view field, std::uint64_t compressed, std::uint64_t size) {
  const std::string claim = "Chunk uncompressed_size " + std::to_string(size);
  if (field.empty()) {
    if (size != compressed) {
      throw std::runtime_error(claim + " differs from its compressed_size " +
                               std::to_string(compressed) + " (no compression)");
    }
    return;
  }
  if (field != "zstd" && field != "lz4") {
    throw std::runtime_error("unknown chunk compression '" + std::string(field) + "'");
  }
  if (size > kMaxChunkBytes) {
    throw std::runtime_error(claim + " is over the limit of " + std::to_string(kMaxChunkBytes) +
                             " bytes");
  }
  const std::uint64_t ratio = field == "zstd" ? kZstdMaxRatio : kLz4MaxRatio;
  if (size / ratio > compressed) {
    throw std::runtime_error(claim + " is more than " + std::string(field) + " gives from " +
                             "compressed_size " + std::to_string(compressed) + " (" +
                             std::to_string(ratio) + " bytes per byte at most)");
  }
}
}  // namespace

Bytes decompress(std::string_view field, std::span<const std::uint8_t> data, std::uint64_t size) {
  check_size(field, data.size(), size);
  if (field.empty()) return Bytes(data.begin(), data.end());
  Bytes out(size);
  if (field == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != size) throw std::runtime_error("zstd chunk gives fewer bytes than its size");
    return out;
  }
  if (field == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
      throw std::runtime_error("lz4: no decompression context");
    }
    std::size_t in_pos = 0, out_pos = 0, r = 1;
    while (r != 0 && in_pos < data.size()) {
      std::size_t in_n = data.size() - in_pos, out_n = out.size() - out_pos;
      r = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, data.data() + in_pos, &in_n, nullptr);
      if (LZ4F_isError(r)) {
        LZ4F_freeDecompressionContext(ctx);
        throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
      }
      in_pos += in_n;
      out_pos += out_n;
      if (in_n == 0 && out_n == 0) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (out_pos != size) throw std::runtime_error("lz4 chunk gives fewer bytes than its size");
    return out;
  }
  return out;  // not reached: check_size() knows every compression
}

namespace record {

using Span = std::span<const std::uint8_t>;

Bytes header(std::string_view profile, std::string_view library) {
  return wire::record(kHeader, profile, library);
}

Bytes footer(std::uint64_t summary_start, std::uint64_t summary_offset_start,
             std::uint32_t summary_crc) {
  return wire::record(kFooter, summary_start, summary_offset_start, summary_crc);
}

Bytes schema(const Schema& s) {
  return wire::record(kSchema, s.id, s.name, s.encoding, static_cast<std::uint32_t>(s.data.size()),
                      Span(s.data));
}

Bytes channel(const Channel& c) {
  return wire::record(kChannel, c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
}

Bytes message(const Message& msg) {
  return wire::record(kMessage, msg.channel_id, msg.sequence, msg.log_time, msg.publish_time,
                      Span(msg.data));
}

Bytes chunk(std::uint64_t start_time, std::uint64_t end_time, std::uint64_t uncompressed_size,
            std::uint32_t uncompressed_crc, std::string_view compression, Span records) {
  return wire::record(kChunk, start_time, end_time, uncompressed_size, uncompressed_crc,
                      compression, static_cast<std::uint64_t>(records.size()), records);
}

Bytes message_index(std::uint16_t channel_id,
                    const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  return wire::record(kMessageIndex, channel_id, entries);
}

Bytes chunk_index(const ChunkIndex& c) {
  return wire::record(kChunkIndex, c.message_start_time, c.message_end_time, c.chunk_start_offset,
                      c.chunk_length, c.message_index_offsets, c.message_index_length,
                      c.compression, c.compressed_size, c.uncompressed_size);
}

Bytes statistics(const Statistics& s) {
  return wire::record(kStatistics, s.message_count, s.schema_count, s.channel_count,
                      s.attachment_count, s.metadata_count, s.chunk_count, s.message_start_time,
                      s.message_end_time, s.channel_message_counts);
}

Bytes summary_offset(std::uint8_t group_opcode, std::uint64_t group_start,
                     std::uint64_t group_length) {
  return wire::record(kSummaryOffset, group_opcode, group_start, group_length);
}

Bytes data_end(std::uint32_t data_section_crc) { return wire::record(kDataEnd, data_section_crc); }

}  // namespace record
}  // namespace twr::mcap
