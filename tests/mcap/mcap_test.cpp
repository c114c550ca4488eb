// The MCAP writer and reader against records laid out by hand from the specification
// (every field little-endian; strings uint32 length + bytes; maps and arrays uint32 byte
// length + entries; a record is opcode, uint64 content length, content).
#include "mcap/mcap.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using twr::mcap::Bytes;
namespace mcap = twr::mcap;

// The test's own little-endian layout (not the library's).
struct Hand {
  Bytes b;
  Hand& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  Hand& s(const std::string& text) {
    le(text.size(), 4);
    for (char c : text) b.push_back(static_cast<std::uint8_t>(c));
    return *this;
  }
  Hand& raw(const Bytes& x) {
    b.insert(b.end(), x.begin(), x.end());
    return *this;
  }
  Hand& magic() { return raw(Bytes{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'}); }
  // A record around `content`.
  Hand& rec(std::uint8_t op, const Hand& content) {
    b.push_back(op);
    le(content.b.size(), 8);
    return raw(content.b);
  }
};

Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("twr_mcap_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(McapCrc, CheckValueOfTheIeeeCrc32) {
  const std::string s = "123456789";
  EXPECT_EQ(mcap::crc32(Bytes(s.begin(), s.end())), 0xCBF43926U);
  // Continued in two parts gives the same.
  const std::uint32_t a = mcap::crc32(Bytes(s.begin(), s.begin() + 4));
  EXPECT_EQ(mcap::crc32(Bytes(s.begin() + 4, s.end()), a), 0xCBF43926U);
}

TEST(McapRecords, HeaderAndMessageByteForByte) {
  // Header: opcode 0x01, length 4+1 + 4+3 = 12, profile "p", library "lib".
  const Bytes header{0x01, 12, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 'p', 3, 0, 0, 0, 'l', 'i', 'b'};
  EXPECT_EQ(mcap::record::header("p", "lib"), header);
  // Message: channel 2, sequence 7, log 0x0102, publish 5, data {0xAA, 0xBB}:
  // 2 + 4 + 8 + 8 + 2 = 24 bytes of content.
  const Bytes message{0x05, 24, 0, 0, 0, 0, 0, 0, 0, 2, 0, 7, 0, 0, 0,    0x02, 0x01,
                      0,    0,  0, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 0xAA, 0xBB};
  EXPECT_EQ(mcap::record::message({2, 7, 0x0102, 5, {0xAA, 0xBB}}), message);
  // Data End: the CRC alone.
  EXPECT_EQ(mcap::record::data_end(0x11223344U),
            (Bytes{0x0F, 4, 0, 0, 0, 0, 0, 0, 0, 0x44, 0x33, 0x22, 0x11}));
  // Summary Offset: opcode byte of the group, its start and length.
  Hand so;
  so.le(0x04, 1).le(100, 8).le(37, 8);
  EXPECT_EQ(mcap::record::summary_offset(0x04, 100, 37), Hand().rec(0x0E, so).b);
}

TEST(McapRecords, ChannelWithMetadataAndChunkIndex) {
  Hand meta;
  meta.s("k").s("v");
  Hand ch;
  ch.le(3, 2).le(1, 2).s("twr/1/state").s("cdr").le(meta.b.size(), 4).raw(meta.b);
  EXPECT_EQ(mcap::record::channel({3, 1, "twr/1/state", "cdr", {{"k", "v"}}}),
            Hand().rec(0x04, ch).b);

  mcap::ChunkIndex ci;
  ci.message_start_time = 10;
  ci.message_end_time = 20;
  ci.chunk_start_offset = 30;
  ci.chunk_length = 40;
  ci.message_index_offsets = {{1, 70}, {2, 95}};
  ci.message_index_length = 50;
  ci.compression = "zstd";
  ci.compressed_size = 60;
  ci.uncompressed_size = 80;
  Hand c;
  c.le(10, 8).le(20, 8).le(30, 8).le(40, 8).le(20, 4).le(1, 2).le(70, 8).le(2, 2).le(95, 8);
  c.le(50, 8).s("zstd").le(60, 8).le(80, 8);
  EXPECT_EQ(mcap::record::chunk_index(ci), Hand().rec(0x08, c).b);
}

// A whole file, uncompressed chunks: one schema, one channel, two messages in one chunk,
// every offset and CRC of the summary laid out by hand.
TEST(McapWriter, WholeUncompressedFileByteForByte) {
  const std::string path = temp_path("whole.mcap");
  {
    mcap::Writer w(path, {.compression = mcap::Compression::kNone, .library = "t"});
    const auto sid = w.add_schema("twr::RobotState", "omgidl", Bytes{'x'});
    const auto cid = w.add_channel(sid, "twr/0/state", "cdr");
    ASSERT_EQ(sid, 1);
    ASSERT_EQ(cid, 1);
    w.write(cid, 0, 100, 90, Bytes{1, 2, 3});
    w.write(cid, 1, 200, 190, Bytes{4});
    w.close();
  }
  Hand schema_c;
  schema_c.le(1, 2).s("twr::RobotState").s("omgidl").le(1, 4).raw(Bytes{'x'});
  Hand channel_c;
  channel_c.le(1, 2).le(1, 2).s("twr/0/state").s("cdr").le(0, 4);
  const Bytes schema = Hand().rec(0x03, schema_c).b;
  const Bytes channel = Hand().rec(0x04, channel_c).b;
  Hand m1c, m2c;
  m1c.le(1, 2).le(0, 4).le(100, 8).le(90, 8).raw(Bytes{1, 2, 3});
  m2c.le(1, 2).le(1, 4).le(200, 8).le(190, 8).raw(Bytes{4});
  Hand records;
  records.rec(0x05, m1c);
  const std::uint64_t m2_offset = records.b.size();
  records.rec(0x05, m2c);
  Hand chunk_c;
  chunk_c.le(100, 8).le(200, 8).le(records.b.size(), 8).le(mcap::crc32(records.b), 4).s("");
  chunk_c.le(records.b.size(), 8).raw(records.b);
  const Bytes chunk = Hand().rec(0x06, chunk_c).b;
  Hand mi_c;
  mi_c.le(1, 2).le(32, 4).le(100, 8).le(0, 8).le(200, 8).le(m2_offset, 8);
  const Bytes mindex = Hand().rec(0x07, mi_c).b;

  Hand file;
  file.magic().rec(0x01, Hand().s("").s("t"));
  file.raw(schema).raw(channel);
  const std::uint64_t chunk_at = file.b.size();
  file.raw(chunk);
  const std::uint64_t mindex_at = file.b.size();
  file.raw(mindex);
  file.rec(0x0F, Hand().le(mcap::crc32(file.b), 4));
  const std::uint64_t summary_at = file.b.size();
  file.raw(schema).raw(channel);
  const std::uint64_t ci_at = file.b.size();
  Hand ci;
  ci.le(100, 8).le(200, 8).le(chunk_at, 8).le(chunk.size(), 8).le(10, 4).le(1, 2).le(mindex_at, 8);
  ci.le(mindex.size(), 8).s("").le(records.b.size(), 8).le(records.b.size(), 8);
  file.rec(0x08, ci);
  const std::uint64_t stats_at = file.b.size();
  Hand st;
  st.le(2, 8).le(1, 2).le(1, 4).le(0, 4).le(0, 4).le(1, 4).le(100, 8).le(200, 8);
  st.le(10, 4).le(1, 2).le(2, 8);
  file.rec(0x0B, st);
  const std::uint64_t offsets_at = file.b.size();
  file.rec(0x0E, Hand().le(0x03, 1).le(summary_at, 8).le(schema.size(), 8));
  file.rec(0x0E, Hand().le(0x04, 1).le(summary_at + schema.size(), 8).le(channel.size(), 8));
  file.rec(0x0E, Hand().le(0x08, 1).le(ci_at, 8).le(stats_at - ci_at, 8));
  file.rec(0x0E, Hand().le(0x0B, 1).le(stats_at, 8).le(offsets_at - stats_at, 8));
  const std::size_t footer_at = file.b.size();
  file.b.push_back(0x02);
  file.le(20, 8).le(summary_at, 8).le(offsets_at, 8);
  const Bytes summary_part(file.b.begin() + static_cast<long>(summary_at), file.b.end());
  file.le(mcap::crc32(summary_part), 4).magic();
  ASSERT_EQ(file.b.size(), footer_at + 29 + 8);

  const Bytes written = slurp(path);
  ASSERT_EQ(written.size(), file.b.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    ASSERT_EQ(written[i], file.b[i]) << "first difference at byte " << i;
  }
  std::remove(path.c_str());
}

void round_trip(mcap::Compression c, const std::string& name) {
  const std::string path = temp_path(name);
  {
    mcap::Writer w(path, {.compression = c, .chunk_messages = 50});
    const auto s = w.add_schema("twr::RobotState", "omgidl", Bytes{'i', 'd', 'l'});
    const auto a = w.add_channel(s, "twr/0/state", "cdr");
    const auto b = w.add_channel(s, "twr/1/state", "cdr");
    for (std::uint32_t i = 0; i < 120; ++i) {
      Bytes d(40, static_cast<std::uint8_t>(i));
      w.write(i % 2 == 0 ? a : b, i, 1000 + i, 900 + i, d);
    }
    w.close();
  }
  const mcap::File f = mcap::read_file(path);
  EXPECT_TRUE(f.complete) << f.cut;
  EXPECT_EQ(f.chunks, 3U);
  ASSERT_EQ(f.messages.size(), 120U);
  for (std::uint32_t i = 0; i < 120; ++i) {
    EXPECT_EQ(f.messages[i].sequence, i);
    EXPECT_EQ(f.messages[i].log_time, 1000U + i);
    EXPECT_EQ(f.messages[i].publish_time, 900U + i);
    EXPECT_EQ(f.messages[i].data, Bytes(40, static_cast<std::uint8_t>(i)));
  }
  ASSERT_TRUE(f.statistics);
  EXPECT_EQ(f.statistics->message_count, 120U);
  EXPECT_EQ(f.statistics->chunk_count, 3U);
  EXPECT_EQ(f.statistics->channel_message_counts.at(1), 60U);
  // From the Footer: each chunk index points at a Chunk, each message index offset at a
  // Message Index of that channel.
  const mcap::Summary s = mcap::read_summary(path);
  const Bytes bytes = slurp(path);
  ASSERT_EQ(s.chunk_indexes.size(), 3U);
  EXPECT_EQ(s.channels.at(2).topic, "twr/1/state");
  EXPECT_EQ(s.schemas.at(1).name, "twr::RobotState");
  for (const auto& ci : s.chunk_indexes) {
    EXPECT_EQ(bytes.at(ci.chunk_start_offset), 0x06);
    EXPECT_EQ(ci.compression, std::string(mcap::compression_field(c)));
    for (const auto& [ch, off] : ci.message_index_offsets) {
      EXPECT_EQ(bytes.at(off), 0x07);
      EXPECT_EQ(bytes.at(off + 9), ch);
    }
  }
  std::remove(path.c_str());
}

TEST(McapWriter, RoundTripNone) { round_trip(mcap::Compression::kNone, "none.mcap"); }
TEST(McapWriter, RoundTripZstd) { round_trip(mcap::Compression::kZstd, "zstd.mcap"); }
TEST(McapWriter, RoundTripLz4) { round_trip(mcap::Compression::kLz4, "lz4.mcap"); }

// A writer killed after its second chunk: the file ends inside the third (as a SIGKILL
// leaves it); the reader returns the two whole chunks and says where the file was cut.
TEST(McapReader, FileCutInsideAChunkReadsToItsLastWholeChunk) {
  const std::string path = temp_path("cut.mcap");
  const std::string cut = temp_path("cut2.mcap");
  std::size_t after_two = 0;
  {
    mcap::Writer w(path, {.compression = mcap::Compression::kZstd, .chunk_messages = 10});
    const auto c = w.add_channel(w.add_schema("S", "omgidl", {}), "twr/roster", "cdr");
    for (std::uint32_t i = 0; i < 20; ++i) w.write(c, i, i, i, Bytes(16, 7));
    after_two = slurp(path).size();
    for (std::uint32_t i = 20; i < 30; ++i) w.write(c, i, i, i, Bytes(16, 7));
    w.close();
  }
  const Bytes whole = slurp(path);
  {
    std::ofstream out(cut, std::ios::binary);
    out.write(reinterpret_cast<const char*>(whole.data()), static_cast<long>(after_two + 30));
  }
  const mcap::File f = mcap::read_file(cut);
  EXPECT_FALSE(f.complete);
  EXPECT_EQ(f.chunks, 2U);
  EXPECT_EQ(f.messages.size(), 20U);
  EXPECT_NE(f.cut.find("inside a Chunk record"), std::string::npos) << f.cut;
  EXPECT_NE(f.cut.find("read 2 whole chunks, 20 messages"), std::string::npos) << f.cut;
  EXPECT_THROW(mcap::read_summary(cut), std::runtime_error);
  std::remove(path.c_str());
  std::remove(cut.c_str());
}

TEST(McapReader, CorruptChunkAndNotMcapAreErrors) {
  const std::string path = temp_path("bad.mcap");
  {
    mcap::Writer w(path, {.compression = mcap::Compression::kNone});
    const auto c = w.add_channel(w.add_schema("S", "omgidl", {}), "t", "cdr");
    w.write(c, 0, 1, 1, Bytes(8, 1));
    w.close();
  }
  Bytes b = slurp(path);
  const mcap::Summary s = mcap::read_summary(path);
  // The last byte of the (uncompressed) chunk's records: a message data byte.
  const auto& ci = s.chunk_indexes.at(0);
  b.at(ci.chunk_start_offset + ci.chunk_length - 1) ^= 0xFF;
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
  }
  try {
    mcap::read_file(path);
    FAIL() << "a corrupt chunk was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("chunk CRC does not match"), std::string::npos)
        << e.what();
  }
  {
    std::ofstream out(path);
    out << "t,robot\n";
  }
  EXPECT_THROW(mcap::read_file(path), std::runtime_error);
  EXPECT_THROW(mcap::read_file(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

TEST(McapCompression, NamesAndUnknownField) {
  EXPECT_EQ(mcap::parse_compression("zstd"), mcap::Compression::kZstd);
  EXPECT_EQ(mcap::parse_compression("lz4"), mcap::Compression::kLz4);
  EXPECT_EQ(mcap::parse_compression("none"), mcap::Compression::kNone);
  EXPECT_FALSE(mcap::parse_compression("gzip"));
  EXPECT_THROW(mcap::decompress("brotli", Bytes{1}, 1), std::runtime_error);
}

}  // namespace
