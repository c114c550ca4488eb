// reader.cpp: read_file() and read_summary() (mcap.hpp).
#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "mcap/mcap.hpp"
#include "mcap/wire.hpp"

namespace twr::mcap {

namespace {

Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("mcap: cannot open '" + path + "'");
  Bytes b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return b;
}

const char* opcode_name(std::uint8_t op) {
  switch (op) {
    case kHeader:
      return "Header";
    case kFooter:
      return "Footer";
    case kSchema:
      return "Schema";
    case kChannel:
      return "Channel";
    case kMessage:
      return "Message";
    case kChunk:
      return "Chunk";
    case kMessageIndex:
      return "Message Index";
    case kChunkIndex:
      return "Chunk Index";
    case kStatistics:
      return "Statistics";
    case kSummaryOffset:
      return "Summary Offset";
    case kDataEnd:
      return "Data End";
    default:
      return "unknown";
  }
}

Schema parse_schema(wire::In in) {
  Schema s;
  wire::read_fields(in, s.id, s.name, s.encoding);
  auto d = in.raw(in.u32());
  s.data.assign(d.begin(), d.end());
  return s;
}

Channel parse_channel(wire::In in) {
  Channel c;
  wire::read_fields(in, c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
  return c;
}

Message parse_message(wire::In in) {
  Message msg;
  wire::read_fields(in, msg.channel_id, msg.sequence, msg.log_time, msg.publish_time);
  auto d = in.rest();
  msg.data.assign(d.begin(), d.end());
  return msg;
}

ChunkIndex parse_chunk_index(wire::In in) {
  ChunkIndex c;
  wire::read_fields(in, c.message_start_time, c.message_end_time, c.chunk_start_offset,
                    c.chunk_length, c.message_index_offsets, c.message_index_length, c.compression,
                    c.compressed_size, c.uncompressed_size);
  return c;
}

Statistics parse_statistics(wire::In in) {
  Statistics s;
  wire::read_fields(in, s.message_count, s.schema_count, s.channel_count, s.attachment_count,
                    s.metadata_count, s.chunk_count, s.message_start_time, s.message_end_time,
                    s.channel_message_counts);
  return s;
}

// The records of a summary section, [begin, end).
void parse_summary(std::span<const std::uint8_t> b, Summary& out) {
  wire::In in{b};
  while (in.pos < b.size()) {
    const std::uint8_t op = in.u8();
    wire::In content{in.raw(in.u64())};
    switch (op) {
      case kSchema: {
        Schema s = parse_schema(content);
        out.schemas[s.id] = std::move(s);
        break;
      }
      case kChannel: {
        Channel c = parse_channel(content);
        out.channels[c.id] = std::move(c);
        break;
      }
      case kChunkIndex:
        out.chunk_indexes.push_back(parse_chunk_index(content));
        break;
      case kStatistics:
        out.statistics = parse_statistics(content);
        break;
      default:
        break;  // summary offsets, records of other kinds
    }
  }
}

struct FooterAt {
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::uint32_t crc = 0;
};

// The Footer record at `at` (opcode byte); throws if it is not one.
FooterAt parse_footer(std::span<const std::uint8_t> b, std::size_t at) {
  wire::In in{b.subspan(at)};
  if (in.u8() != kFooter || in.u64() != 20) throw std::runtime_error("no Footer record");
  FooterAt f;
  f.summary_start = in.u64();
  f.summary_offset_start = in.u64();
  f.crc = in.u32();
  return f;
}

void check_summary_crc(std::span<const std::uint8_t> b, std::size_t footer_at, const FooterAt& f) {
  if (f.crc == 0 || f.summary_start == 0) return;  // no CRC written
  if (f.summary_start > footer_at) throw std::runtime_error("summary starts after the Footer");
  const std::uint32_t crc =
      crc32(b.subspan(f.summary_start, footer_at + 1 + 8 + 16 - f.summary_start));
  if (crc != f.crc) throw std::runtime_error("summary CRC does not match");
}

}  // namespace

File read_file(const std::string& path) {
  const Bytes bytes = slurp(path);
  const std::span<const std::uint8_t> b(bytes);
  auto fail = [&](std::size_t at, const std::string& what) -> std::runtime_error {
    return std::runtime_error("mcap: '" + path + "' at byte " + std::to_string(at) + ": " + what);
  };
  if (b.size() < 8 || std::memcmp(b.data(), kMagic, 8) != 0) {
    throw std::runtime_error("mcap: '" + path + "' is not an MCAP file (no magic at its start)");
  }
  File f;
  std::size_t pos = 8;
  std::size_t data_end_at = 0;
  auto cut_here = [&](const std::string& where) {
    f.cut = where + ": read " + std::to_string(f.chunks) + " whole chunks, " +
            std::to_string(f.messages.size()) + " messages";
  };
  auto add_inner = [&](std::uint8_t op, wire::In content) {
    if (op == kSchema) {
      Schema s = parse_schema(content);
      f.schemas[s.id] = std::move(s);
    } else if (op == kChannel) {
      Channel c = parse_channel(content);
      f.channels[c.id] = std::move(c);
    } else if (op == kMessage) {
      f.messages.push_back(parse_message(content));
    }
  };
  // The data section.
  while (true) {
    if (b.size() - pos < 9) {
      cut_here(b.size() == pos ? "file ends at byte " + std::to_string(pos) + " with no Data End"
                               : "file ends at byte " + std::to_string(b.size()) +
                                     " inside a record's opcode and length (starts at byte " +
                                     std::to_string(pos) + ")");
      return f;
    }
    wire::In head{b.subspan(pos, 9)};
    const std::uint8_t op = head.u8();
    const std::uint64_t len = head.u64();
    if (b.size() - pos - 9 < len) {
      cut_here("file ends at byte " + std::to_string(b.size()) + " inside a " + opcode_name(op) +
               " record (starts at byte " + std::to_string(pos) + ", " + std::to_string(len + 9) +
               " bytes long)");
      return f;
    }
    wire::In content{b.subspan(pos + 9, len)};
    try {
      if (op == kHeader) {
        f.profile = content.str();
        f.library = content.str();
      } else if (op == kChunk) {
        content.u64();  // message start time
        content.u64();  // message end time
        const std::uint64_t size = content.u64();
        const std::uint32_t crc = content.u32();
        const std::string compression = content.str();
        const auto body = content.raw(content.u64());
        const Bytes records = decompress(compression, body, size);
        if (crc != 0 && crc32(records) != crc) throw fail(pos, "chunk CRC does not match");
        wire::In in{records};
        while (in.pos < records.size()) {
          const std::uint8_t inner = in.u8();
          add_inner(inner, wire::In{in.raw(in.u64())});
        }
        ++f.chunks;
      } else if (op == kDataEnd) {
        const std::uint32_t crc = content.u32();
        if (crc != 0 && crc32(b.first(pos)) != crc)
          throw fail(pos, "data section CRC does not match");
        data_end_at = pos;
        pos += 9 + len;
        break;
      } else {
        add_inner(op, content);
      }
    } catch (const std::out_of_range&) {
      throw fail(pos, std::string("malformed ") + opcode_name(op) + " record");
    } catch (const std::runtime_error& e) {
      if (std::string(e.what()).starts_with("mcap:")) throw;
      throw fail(pos, e.what());
    }
    pos += 9 + len;
  }
  // The summary, the summary offsets and the Footer.
  if (b.size() < pos + 29 + 8 || std::memcmp(b.data() + b.size() - 8, kMagic, 8) != 0) {
    cut_here("file ends at byte " + std::to_string(b.size()) + " after the Data End at byte " +
             std::to_string(data_end_at) + " (summary or Footer cut)");
    return f;
  }
  const std::size_t footer_at = b.size() - 8 - 29;
  try {
    const FooterAt footer = parse_footer(b, footer_at);
    check_summary_crc(b, footer_at, footer);
    Summary s;
    if (footer.summary_start != 0) {
      parse_summary(
          b.subspan(footer.summary_start, footer.summary_offset_start != 0
                                              ? footer.summary_offset_start - footer.summary_start
                                              : footer_at - footer.summary_start),
          s);
    }
    f.statistics = s.statistics;
    f.chunk_indexes = std::move(s.chunk_indexes);
  } catch (const std::out_of_range&) {
    throw fail(footer_at, "malformed summary");
  } catch (const std::runtime_error& e) {
    throw fail(footer_at, e.what());
  }
  f.complete = true;
  return f;
}

Summary read_summary(const std::string& path) {
  const Bytes bytes = slurp(path);
  const std::span<const std::uint8_t> b(bytes);
  if (b.size() < 8 + 29 + 8 || std::memcmp(b.data() + b.size() - 8, kMagic, 8) != 0) {
    throw std::runtime_error("mcap: '" + path + "' has no magic at its end (cut short?)");
  }
  const std::size_t footer_at = b.size() - 8 - 29;
  Summary s;
  try {
    const FooterAt footer = parse_footer(b, footer_at);
    if (footer.summary_start == 0) throw std::runtime_error("no summary section");
    check_summary_crc(b, footer_at, footer);
    const std::size_t end =
        footer.summary_offset_start != 0 ? footer.summary_offset_start : footer_at;
    parse_summary(b.subspan(footer.summary_start, end - footer.summary_start), s);
  } catch (const std::out_of_range&) {
    throw std::runtime_error("mcap: '" + path + "': malformed summary");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("mcap: '" + path + "': " + e.what());
  }
  return s;
}

}  // namespace twr::mcap
