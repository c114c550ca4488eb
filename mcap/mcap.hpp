// mcap.hpp: MCAP files (the container format of mcap.dev, major version 0), written and
// read from the format's specification. No DDS, no threads.
//
// A file is  <magic><Header><data section><DataEnd><summary section><summary offsets>
// <Footer><magic>. The Writer puts Schema and Channel records straight into the data
// section, messages into Chunks (compressed with none, zstd or lz4 frames), each Chunk
// followed by one Message Index per channel in it; the summary repeats every Schema and
// Channel and holds a Chunk Index per chunk and the Statistics, so that a reader can go
// from the Footer to any chunk. Each written chunk is flushed to the file, so a writer
// killed at any moment leaves a file that read_file() reads up to its last whole chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace twr::mcap {

using Bytes = std::vector<std::uint8_t>;

// The 8 bytes at both ends of a file: 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

enum class Compression { kNone, kZstd, kLz4 };
// "none", "zstd" or "lz4"; nullopt for anything else.
std::optional<Compression> parse_compression(std::string_view name);
// The value of a Chunk's compression field: "", "zstd", "lz4".
std::string_view compression_field(Compression c);

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) continued from `crc` (0 to start).
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

// The largest uncompressed size a Chunk may claim: far above a Writer's chunks
// (chunk_bytes plus one message; 1 MiB by default, 4 MiB in a Recorder).
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{256} << 20;

// Compresses / decompresses a chunk's records. decompress throws std::runtime_error naming
// the field and its value if `size` (the Chunk's uncompressed_size) is over kMaxChunkBytes
// or more than `data` can give (32768 bytes per byte with zstd, 256 with lz4, the same
// size uncompressed), before allocating it; and if the data is not valid or does not give
// `size` bytes.
Bytes compress(Compression c, std::span<const std::uint8_t> data);
Bytes decompress(std::string_view compression_field, std::span<const std::uint8_t> data,
                 std::uint64_t size);

struct Schema {
  std::uint16_t id = 0;
  std::string name;      // e.g. "twr::RobotState"
  std::string encoding;  // e.g. "omgidl"
  Bytes data;            // the schema's text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // [ns]
  std::uint64_t publish_time = 0;  // [ns]
  Bytes data;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;  // the whole Chunk record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// Encoders of whole records (opcode, uint64 content length, content), little-endian.
namespace record {
Bytes header(std::string_view profile, std::string_view library);
Bytes footer(std::uint64_t summary_start, std::uint64_t summary_offset_start,
             std::uint32_t summary_crc);
Bytes schema(const Schema& s);
Bytes channel(const Channel& c);
Bytes message(const Message& m);
Bytes chunk(std::uint64_t start_time, std::uint64_t end_time, std::uint64_t uncompressed_size,
            std::uint32_t uncompressed_crc, std::string_view compression,
            std::span<const std::uint8_t> records);
// entries: (log_time, offset of the message in the chunk's uncompressed records).
Bytes message_index(std::uint16_t channel_id,
                    const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
Bytes chunk_index(const ChunkIndex& c);
Bytes statistics(const Statistics& s);
Bytes summary_offset(std::uint8_t group_opcode, std::uint64_t group_start,
                     std::uint64_t group_length);
Bytes data_end(std::uint32_t data_section_crc);
}  // namespace record

struct WriterOptions {
  Compression compression = Compression::kZstd;
  // A chunk is closed once its uncompressed records reach this size...
  std::size_t chunk_bytes = 1 << 20;
  // ...or it holds this many messages (0: no limit).
  std::size_t chunk_messages = 0;
  std::string profile{};  // Header profile ("" = none)
  std::string library = "twr-convoy mcap";
  // write() writes the chunk itself once it is full (false: the caller takes it, see
  // Writer).
  bool flush_when_full = true;
};

// A closed chunk not yet written: the data-section records added since the last one
// (schemas, channels) and the chunk's messages with their index.
struct PendingChunk {
  Bytes records_before;
  Bytes records;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;
  std::size_t messages = 0;
  std::uint64_t start = 0, end = 0;
};

// Writes one file. Not thread-safe, but split in two sides so that a recorder can compress
// and write on another thread than the one that adds messages: add_schema(),
// add_channel(), write() and take_chunk() touch only the open chunk; write_chunk() only the
// file. Calls on one side must not overlap; the two sides may run at once. close() must
// not overlap anything. Every method throws std::runtime_error naming the file when
// writing fails.
class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and the Header.
  Writer(const std::string& path, WriterOptions options = {});
  ~Writer();  // closes (errors ignored) if close() was not called
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids count from 1. A channel's schema must have been added. The record reaches the
  // file ahead of the next chunk.
  std::uint16_t add_schema(std::string name, std::string encoding, Bytes data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding,
                            std::map<std::string, std::string> metadata = {});
  // Appends a message to the open chunk (and, with flush_when_full, writes the chunk once
  // it is full). Throws std::invalid_argument for an unknown channel.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, std::span<const std::uint8_t> data);
  // True when the open chunk has reached chunk_bytes or chunk_messages.
  bool chunk_full() const;
  std::size_t open_chunk_messages() const { return open_.messages; }
  // Closes the open chunk (it may hold no message) and returns it for write_chunk().
  PendingChunk take_chunk();
  // Writes a taken chunk (nothing if it is empty) and its message indexes, and flushes the
  // file to the operating system.
  void write_chunk(PendingChunk chunk);
  // take_chunk() then write_chunk().
  void flush_chunk() { write_chunk(take_chunk()); }
  // The open chunk, the DataEnd, the summary, the summary offsets, the Footer, the magic.
  void close();
  const std::string& path() const { return path_; }

 private:
  void put(std::span<const std::uint8_t> bytes);
  std::string path_;
  WriterOptions options_;
  // The file's side.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool in_summary_ = false;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk's side.
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  PendingChunk open_;
};

// A file as read by read_file().
struct File {
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  // in file order
  std::size_t chunks = 0;         // whole chunks read
  // The Footer, the summary and the CRCs were read and match: the file is whole.
  bool complete = false;
  // Empty when complete; otherwise what was cut, e.g. "file ends at byte 81920 inside a
  // Chunk record (starts at byte 65536, 40000 bytes long): read 3 whole chunks, 1203
  // messages".
  std::string cut;
  // Chunks that could not be read, each skipped whole with its messages (the others are
  // read): e.g. "Chunk at byte 4096 (2100 bytes, log times 1000..2000): chunk CRC does not
  // match". The file is then not complete.
  std::vector<std::string> skipped;
  std::optional<Statistics> statistics;   // from the summary
  std::vector<ChunkIndex> chunk_indexes;  // from the summary
};

// Reads every record from the start: a file cut short (a writer killed) is read up to its
// last whole record and `cut` says where it ends; a chunk that does not read is skipped and
// named in `skipped`. Throws std::runtime_error naming the file, the byte offset and the
// field with its value for a file that is not MCAP, a file none of whose chunks reads, a
// record outside the chunks that is malformed, a data section CRC that does not match
// (checked when no chunk was skipped), or a Footer whose offsets lie outside the file's
// summary or whose summary does not parse or match its CRC.
File read_file(const std::string& path);
// read_file() of a file's bytes already in memory; `name` stands for the file in errors.
File read_bytes(std::span<const std::uint8_t> bytes, const std::string& name);

// The summary of a whole file, found from its Footer (seeks; reads no chunk). Throws
// std::runtime_error if the file has no Footer or its summary CRC does not match.
struct Summary {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<ChunkIndex> chunk_indexes;
  std::optional<Statistics> statistics;
};
Summary read_summary(const std::string& path);
// read_summary() of a file's bytes already in memory; `name` stands for the file in errors.
Summary read_summary_bytes(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace twr::mcap
