// The MCAP reader on hostile files: forged Footer offsets, chunks that claim any
// uncompressed size, one bad chunk among good ones. Every error is a std::runtime_error
// naming the file, the byte offset and the field with its value.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mcap/mcap.hpp"

namespace {

using twr::mcap::Bytes;
namespace mcap = twr::mcap;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("twr_mcap_hostile_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void spit(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
}

void put_le(Bytes& b, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

// A whole file of 3 chunks of 10 messages each (sequence i, log time 1000 + i).
Bytes three_chunks(mcap::Compression c, const std::string& path) {
  {
    mcap::Writer w(path, {.compression = c, .chunk_messages = 10});
    const auto ch = w.add_channel(w.add_schema("S", "omgidl", {}), "twr/0/state", "cdr");
    for (std::uint32_t i = 0; i < 30; ++i) w.write(ch, i, 1000 + i, 1000 + i, Bytes(16, 7));
    w.close();
  }
  return slurp(path);
}

// The message of the std::runtime_error that `read` throws ("" if it throws none).
template <class Read>
std::string error_of(Read read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The Footer's fields: summary_start at footer + 9, summary_offset_start at + 17, CRC at + 25.
constexpr std::size_t kFooterFromEnd = 8 + 29;

TEST(McapHostile, FooterSummaryStartPastTheEndIsAnErrorNamingTheFile) {
  const std::string path = temp_path("footer_past_end.mcap");
  Bytes b = three_chunks(mcap::Compression::kZstd, path);
  const std::size_t footer = b.size() - kFooterFromEnd;
  const std::uint64_t forged = b.size() + (std::uint64_t{1} << 40);
  put_le(b, footer + 9, forged, 8);
  put_le(b, footer + 25, 0, 4);  // no CRC: nothing checks the summary's bytes
  spit(path, b);
  for (const std::string& e :
       {error_of([&] { mcap::read_file(path); }), error_of([&] { mcap::read_summary(path); })}) {
    EXPECT_NE(e.find("'" + path + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("byte " + std::to_string(footer)), std::string::npos) << e;
    EXPECT_NE(e.find("summary_start " + std::to_string(forged)), std::string::npos) << e;
  }
  std::remove(path.c_str());
}

TEST(McapHostile, FooterSummaryOffsetStartOutsideTheSummaryIsAnError) {
  const std::string path = temp_path("footer_offsets.mcap");
  const Bytes whole = three_chunks(mcap::Compression::kLz4, path);
  const std::size_t footer = whole.size() - kFooterFromEnd;
  // Before the summary's start, and past the Footer.
  for (const std::uint64_t forged : {std::uint64_t{1}, std::uint64_t{footer + 1}}) {
    Bytes b = whole;
    put_le(b, footer + 17, forged, 8);
    put_le(b, footer + 25, 0, 4);
    spit(path, b);
    for (const std::string& e :
         {error_of([&] { mcap::read_file(path); }), error_of([&] { mcap::read_summary(path); })}) {
      EXPECT_NE(e.find("'" + path + "'"), std::string::npos) << e;
      EXPECT_NE(e.find("summary_offset_start " + std::to_string(forged)), std::string::npos) << e;
    }
  }
  std::remove(path.c_str());
}

TEST(McapHostile, FooterSummaryStartInsideTheDataSectionIsAnError) {
  const std::string path = temp_path("footer_in_data.mcap");
  Bytes b = three_chunks(mcap::Compression::kNone, path);
  const std::size_t footer = b.size() - kFooterFromEnd;
  put_le(b, footer + 9, 8, 8);  // the Header's opcode
  put_le(b, footer + 17, 0, 8);
  put_le(b, footer + 25, 0, 4);
  spit(path, b);
  const std::string e = error_of([&] { mcap::read_file(path); });
  EXPECT_NE(e.find("'" + path + "'"), std::string::npos) << e;
  EXPECT_NE(e.find("summary_start 8"), std::string::npos) << e;
  std::remove(path.c_str());
}

// A 100-byte file whose one Chunk claims 1 TiB of records.
TEST(McapHostile, ChunkClaimingAHugeUncompressedSizeIsRefusedBeforeAllocating) {
  const std::string path = temp_path("huge_chunk.mcap");
  Bytes b(mcap::kMagic, mcap::kMagic + 8);
  const Bytes header = mcap::record::header("", "x");
  b.insert(b.end(), header.begin(), header.end());
  const std::size_t chunk_at = b.size();
  const std::uint64_t huge = std::uint64_t{1} << 40;
  const Bytes chunk = mcap::record::chunk(0, 0, huge, 0, "zstd", Bytes(20, 0x5A));
  b.insert(b.end(), chunk.begin(), chunk.end());
  ASSERT_LE(b.size(), 100U);
  spit(path, b);
  const std::string e = error_of([&] { mcap::read_file(path); });
  EXPECT_NE(e.find("'" + path + "'"), std::string::npos) << e;
  EXPECT_NE(e.find("byte " + std::to_string(chunk_at)), std::string::npos) << e;
  EXPECT_NE(e.find("uncompressed_size " + std::to_string(huge)), std::string::npos) << e;
  std::remove(path.c_str());
}

TEST(McapHostile, DecompressCapsTheSizeByTheCompressedSize) {
  const Bytes garbage(40, 0x5A);
  // More than zstd's 32768 or lz4's 256 bytes out per byte in: refused unallocated.
  for (const char* field : {"zstd", "lz4"}) {
    const std::string e = error_of([&] { mcap::decompress(field, garbage, 64 << 20); });
    EXPECT_NE(e.find("uncompressed_size 67108864"), std::string::npos) << field << ": " << e;
    EXPECT_NE(e.find("compressed_size 40"), std::string::npos) << field << ": " << e;
  }
  // A chunk that compresses as well as zstd and lz4 can is read.
  const Bytes zeros(4 << 20, 0);
  for (const auto c : {mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    const Bytes packed = mcap::compress(c, zeros);
    EXPECT_EQ(mcap::decompress(mcap::compression_field(c), packed, zeros.size()), zeros);
  }
}

// The middle chunk of three is bad (each compression's own way); the first and the last
// are read, and `skipped` says which was not and why.
void middle_chunk_skipped(mcap::Compression c, const std::string& name, const std::string& why) {
  const std::string path = temp_path(name);
  Bytes b = three_chunks(c, path);
  const mcap::Summary s = mcap::read_summary(path);
  ASSERT_EQ(s.chunk_indexes.size(), 3U);
  const mcap::ChunkIndex& mid = s.chunk_indexes[1];
  // The records start after opcode, length, 2 times, size, CRC, compression, records length.
  const std::size_t records_at =
      mid.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + mid.compression.size() + 8;
  if (c == mcap::Compression::kNone) {
    b.at(mid.chunk_start_offset + mid.chunk_length - 1) ^= 0xFF;  // a message's byte
  } else {
    for (std::size_t i = 0; i < 4; ++i) b.at(records_at + i) ^= 0xFF;  // the frame's magic
  }
  spit(path, b);
  mcap::File f;
  ASSERT_NO_THROW(f = mcap::read_file(path));
  EXPECT_EQ(f.chunks, 2U);
  ASSERT_EQ(f.messages.size(), 20U);
  EXPECT_EQ(f.messages[9].sequence, 9U);
  EXPECT_EQ(f.messages[10].sequence, 20U);
  EXPECT_FALSE(f.complete);
  ASSERT_EQ(f.skipped.size(), 1U);
  const std::string& note = f.skipped[0];
  EXPECT_NE(note.find("byte " + std::to_string(mid.chunk_start_offset)), std::string::npos) << note;
  EXPECT_NE(note.find("log times 1010..1019"), std::string::npos) << note;
  EXPECT_NE(note.find(why), std::string::npos) << note;
  std::remove(path.c_str());
}

TEST(McapHostile, BadCrcChunkInTheMiddleIsSkipped) {
  middle_chunk_skipped(mcap::Compression::kNone, "mid_crc.mcap", "chunk CRC does not match");
}
TEST(McapHostile, ZstdErrorChunkInTheMiddleIsSkipped) {
  middle_chunk_skipped(mcap::Compression::kZstd, "mid_zstd.mcap", "zstd: ");
}
TEST(McapHostile, Lz4ErrorChunkInTheMiddleIsSkipped) {
  middle_chunk_skipped(mcap::Compression::kLz4, "mid_lz4.mcap", "lz4: ");
}

}  // namespace
