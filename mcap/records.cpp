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

Bytes decompress(std::string_view field, std::span<const std::uint8_t> data, std::uint64_t size) {
  if (field.empty()) {
    if (data.size() != size) throw std::runtime_error("uncompressed chunk size differs");
    return Bytes(data.begin(), data.end());
  }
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
  throw std::runtime_error("unknown chunk compression '" + std::string(field) + "'");
}

namespace record {

Bytes header(std::string_view profile, std::string_view library) {
  wire::Out o;
  o.str(profile);
  o.str(library);
  return o.record(kHeader);
}

Bytes footer(std::uint64_t summary_start, std::uint64_t summary_offset_start,
             std::uint32_t summary_crc) {
  wire::Out o;
  o.u64(summary_start);
  o.u64(summary_offset_start);
  o.u32(summary_crc);
  return o.record(kFooter);
}

Bytes schema(const Schema& s) {
  wire::Out o;
  o.u16(s.id);
  o.str(s.name);
  o.str(s.encoding);
  o.u32(static_cast<std::uint32_t>(s.data.size()));
  o.raw(s.data);
  return o.record(kSchema);
}

Bytes channel(const Channel& c) {
  wire::Out o;
  o.u16(c.id);
  o.u16(c.schema_id);
  o.str(c.topic);
  o.str(c.message_encoding);
  wire::Out m;
  for (const auto& [k, v] : c.metadata) {
    m.str(k);
    m.str(v);
  }
  o.u32(static_cast<std::uint32_t>(m.bytes.size()));
  o.raw(m.bytes);
  return o.record(kChannel);
}

Bytes message(const Message& msg) {
  wire::Out o;
  o.u16(msg.channel_id);
  o.u32(msg.sequence);
  o.u64(msg.log_time);
  o.u64(msg.publish_time);
  o.raw(msg.data);
  return o.record(kMessage);
}

Bytes chunk(std::uint64_t start_time, std::uint64_t end_time, std::uint64_t uncompressed_size,
            std::uint32_t uncompressed_crc, std::string_view compression,
            std::span<const std::uint8_t> records) {
  wire::Out o;
  o.u64(start_time);
  o.u64(end_time);
  o.u64(uncompressed_size);
  o.u32(uncompressed_crc);
  o.str(compression);
  o.u64(records.size());
  o.raw(records);
  return o.record(kChunk);
}

Bytes message_index(std::uint16_t channel_id,
                    const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  wire::Out o;
  o.u16(channel_id);
  o.u32(static_cast<std::uint32_t>(entries.size() * 16));
  for (const auto& [t, off] : entries) {
    o.u64(t);
    o.u64(off);
  }
  return o.record(kMessageIndex);
}

Bytes chunk_index(const ChunkIndex& c) {
  wire::Out o;
  o.u64(c.message_start_time);
  o.u64(c.message_end_time);
  o.u64(c.chunk_start_offset);
  o.u64(c.chunk_length);
  o.u32(static_cast<std::uint32_t>(c.message_index_offsets.size() * 10));
  for (const auto& [id, off] : c.message_index_offsets) {
    o.u16(id);
    o.u64(off);
  }
  o.u64(c.message_index_length);
  o.str(c.compression);
  o.u64(c.compressed_size);
  o.u64(c.uncompressed_size);
  return o.record(kChunkIndex);
}

Bytes statistics(const Statistics& s) {
  wire::Out o;
  o.u64(s.message_count);
  o.u16(s.schema_count);
  o.u32(s.channel_count);
  o.u32(s.attachment_count);
  o.u32(s.metadata_count);
  o.u32(s.chunk_count);
  o.u64(s.message_start_time);
  o.u64(s.message_end_time);
  o.u32(static_cast<std::uint32_t>(s.channel_message_counts.size() * 10));
  for (const auto& [id, n] : s.channel_message_counts) {
    o.u16(id);
    o.u64(n);
  }
  return o.record(kStatistics);
}

Bytes summary_offset(std::uint8_t group_opcode, std::uint64_t group_start,
                     std::uint64_t group_length) {
  wire::Out o;
  o.u8(group_opcode);
  o.u64(group_start);
  o.u64(group_length);
  return o.record(kSummaryOffset);
}

Bytes data_end(std::uint32_t data_section_crc) {
  wire::Out o;
  o.u32(data_section_crc);
  return o.record(kDataEnd);
}

}  // namespace record
}  // namespace twr::mcap
