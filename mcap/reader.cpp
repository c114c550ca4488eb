// reader.cpp: read_file() and read_summary() (mcap.hpp).
#include <algorithm>
#include <cstring>
#include <fstream>
#include <new>
#include <optional>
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

// The summary's records, [begin, end) of the file: the Footer's offsets checked against
// the file (the summary lies between the data section's end `data_end` and the Footer at
// `footer_at`; its offsets, if any, follow it), then its CRC. Empty without a summary.
std::span<const std::uint8_t> summary_of(std::span<const std::uint8_t> b, std::size_t footer_at,
                                         std::size_t data_end, const FooterAt& f) {
  const std::string start = "Footer summary_start " + std::to_string(f.summary_start);
  const std::string offsets =
      "Footer summary_offset_start " + std::to_string(f.summary_offset_start);
  if (f.summary_start == 0) {
    if (f.summary_offset_start != 0) throw std::runtime_error(offsets + " with no summary");
    return {};
  }
  if (f.summary_start > footer_at) {
    throw std::runtime_error(start + " lies past the Footer (at byte " + std::to_string(footer_at) +
                             ")");
  }
  if (f.summary_start < data_end) {
    throw std::runtime_error(start + " lies inside the data section (it ends at byte " +
                             std::to_string(data_end) + ")");
  }
  const std::uint64_t end = f.summary_offset_start != 0 ? f.summary_offset_start : footer_at;
  if (end < f.summary_start || end > footer_at) {
    throw std::runtime_error(offsets + " lies outside [" + start.substr(7) +
                             ", the Footer at byte " + std::to_string(footer_at) + "]");
  }
  if (f.crc != 0) {
    const std::uint32_t crc =
        crc32(b.subspan(f.summary_start, footer_at + 1 + 8 + 16 - f.summary_start));
    if (crc != f.crc) throw std::runtime_error("summary CRC does not match");
  }
  return b.subspan(f.summary_start, end - f.summary_start);
}

// Adds a Schema, Channel or Message record to `f` (records of other kinds are skipped).
void add_record(File& f, std::uint8_t op, wire::In content) {
  if (op == kSchema) {
    Schema s = parse_schema(content);
    f.schemas[s.id] = std::move(s);
  } else if (op == kChannel) {
    Channel c = parse_channel(content);
    f.channels[c.id] = std::move(c);
  } else if (op == kMessage) {
    f.messages.push_back(parse_message(content));
  }
}

// A Chunk's records, added to `f` only if the whole chunk reads: its fields, its
// decompression and CRC, each record inside. Otherwise returns why not, naming the chunk
// (its offset, length and log times) and nothing is added.
std::optional<std::string> add_chunk(File& f, wire::In content, std::size_t at) {
  std::string chunk = "Chunk at byte " + std::to_string(at) + " (" +
                      std::to_string(content.b.size() + 9) + " bytes";
  try {
    const std::uint64_t start = content.u64(), end = content.u64();
    chunk += ", log times " + std::to_string(start) + ".." + std::to_string(end);
    const std::uint64_t size = content.u64();
    const std::uint32_t crc = content.u32();
    const std::string compression = content.str();
    const auto body = content.raw(content.u64());
    const Bytes records = decompress(compression, body, size);
    if (crc != 0 && crc32(records) != crc) return chunk + "): chunk CRC does not match";
    File part;
    wire::In in{records};
    while (in.pos < records.size()) {
      const std::size_t inner_at = in.pos;
      try {
        const std::uint8_t op = in.u8();
        add_record(part, op, wire::In{in.raw(in.u64())});
      } catch (const std::out_of_range&) {
        return chunk + "): malformed record at byte " + std::to_string(inner_at) +
               " of its records (" + std::to_string(records.size()) + " bytes)";
      }
    }
    for (auto& [id, s] : part.schemas) f.schemas[id] = std::move(s);
    for (auto& [id, c] : part.channels) f.channels[id] = std::move(c);
    for (Message& m : part.messages) f.messages.push_back(std::move(m));
    ++f.chunks;
    return std::nullopt;
  } catch (const std::out_of_range&) {
    return chunk + "): malformed Chunk record";
  } catch (const std::bad_alloc&) {
    return chunk + "): cannot allocate its records";
  } catch (const std::runtime_error& e) {
    return chunk + "): " + e.what();
  }
}

}  // namespace

File read_file(const std::string& path) { return read_bytes(slurp(path), path); }

File read_bytes(std::span<const std::uint8_t> b, const std::string& path) {
  auto fail = [&](std::size_t at, const std::string& what) -> std::runtime_error {
    return std::runtime_error("mcap: '" + path + "' at byte " + std::to_string(at) + ": " + what);
  };
  if (b.size() < 8 || std::memcmp(b.data(), kMagic, 8) != 0) {
    throw std::runtime_error("mcap: '" + path + "' is not an MCAP file (no magic at its start)");
  }
  File f;
  std::size_t pos = 8;
  std::size_t data_end_at = 0;
  std::size_t first_skipped_at = 0;
  // A file whose every chunk was skipped has nothing to give: an error.
  auto checked = [&]() -> File {
    if (f.chunks == 0 && !f.skipped.empty()) {
      throw fail(
          first_skipped_at,
          "no chunk could be read: " + f.skipped.front() +
              (f.skipped.size() > 1 ? " (and " + std::to_string(f.skipped.size() - 1) + " more)"
                                    : std::string()));
    }
    return std::move(f);
  };
  auto cut_here = [&](const std::string& where) {
    f.cut = where + ": read " + std::to_string(f.chunks) + " whole chunks, " +
            std::to_string(f.messages.size()) + " messages";
  };
  // The data section.
  while (true) {
    if (b.size() - pos < 9) {
      cut_here(b.size() == pos ? "file ends at byte " + std::to_string(pos) + " with no Data End"
                               : "file ends at byte " + std::to_string(b.size()) +
                                     " inside a record's opcode and length (starts at byte " +
                                     std::to_string(pos) + ")");
      return checked();
    }
    wire::In head{b.subspan(pos, 9)};
    const std::uint8_t op = head.u8();
    const std::uint64_t len = head.u64();
    if (b.size() - pos - 9 < len) {
      cut_here("file ends at byte " + std::to_string(b.size()) + " inside a " + opcode_name(op) +
               " record (starts at byte " + std::to_string(pos) + ", " +
               (len <= b.size() ? std::to_string(len + 9) + " bytes long"
                                : "content length " + std::to_string(len)) +
               ")");
      return checked();
    }
    wire::In content{b.subspan(pos + 9, len)};
    try {
      if (op == kHeader) {
        f.profile = content.str();
        f.library = content.str();
      } else if (op == kChunk) {
        if (auto why = add_chunk(f, content, pos)) {
          if (f.skipped.empty()) first_skipped_at = pos;
          f.skipped.push_back(std::move(*why));
        }
      } else if (op == kDataEnd) {
        // A skipped chunk's bytes are in the data section's CRC: it is checked when every
        // chunk was read.
        const std::uint32_t crc = content.u32();
        if (crc != 0 && f.skipped.empty() && crc32(b.first(pos)) != crc)
          throw fail(pos, "data section CRC does not match");
        data_end_at = pos;
        pos += 9 + len;
        break;
      } else {
        add_record(f, op, content);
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
    return checked();
  }
  const std::size_t footer_at = b.size() - 8 - 29;
  try {
    const FooterAt footer = parse_footer(b, footer_at);
    Summary s;
    parse_summary(summary_of(b, footer_at, pos, footer), s);
    f.statistics = s.statistics;
    f.chunk_indexes = std::move(s.chunk_indexes);
  } catch (const std::out_of_range&) {
    throw fail(footer_at, "malformed summary");
  } catch (const std::runtime_error& e) {
    throw fail(footer_at, e.what());
  }
  f.complete = f.skipped.empty();
  return checked();
}

Summary read_summary(const std::string& path) { return read_summary_bytes(slurp(path), path); }

Summary read_summary_bytes(std::span<const std::uint8_t> b, const std::string& path) {
  if (b.size() < 8 + 29 + 8 || std::memcmp(b.data() + b.size() - 8, kMagic, 8) != 0) {
    throw std::runtime_error("mcap: '" + path + "' has no magic at its end (cut short?)");
  }
  const std::size_t footer_at = b.size() - 8 - 29;
  auto fail = [&](const std::string& what) -> std::runtime_error {
    return std::runtime_error("mcap: '" + path + "' at byte " + std::to_string(footer_at) + ": " +
                              what);
  };
  Summary s;
  try {
    const FooterAt footer = parse_footer(b, footer_at);
    if (footer.summary_start == 0) throw std::runtime_error("no summary section");
    parse_summary(summary_of(b, footer_at, 8, footer), s);
  } catch (const std::out_of_range&) {
    throw fail("malformed summary");
  } catch (const std::runtime_error& e) {
    throw fail(e.what());
  }
  return s;
}

}  // namespace twr::mcap
