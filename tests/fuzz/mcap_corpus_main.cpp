// twr_mcap_corpus DIR: writes the MCAP reader's seed corpus (tests/fuzz/corpus/mcap) into
// DIR. Every file is made from a whole recording of three chunks (twr/0/state, twr/roster
// with hand-made CDR), broken one way:
//   refused-*   the reader throws (every program exits 1 naming the file): forged Footer
//               offsets and CRC, chunks claiming huge sizes, the only chunk bad, malformed
//               records, not MCAP at all;
//   skipped-*   one bad chunk among good ones: read, the bad one skipped;
//   cut-*       cut at every record boundary and inside every record's opcode and length;
//   whole-*     whole files (none, zstd, lz4);
//   cdr-*       bare CDR samples (the fuzz target feeds its input to the CDR view too).

#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>

#include "mcap/mcap.hpp"

namespace {

namespace mcap = twr::mcap;
using mcap::Bytes;
namespace fs = std::filesystem;

// XCDR1 little-endian: the encapsulation header, each primitive aligned to its size.
struct Cdr {
  Bytes b{0x00, 0x01, 0x00, 0x00};
  template <class T>
  Cdr& put(T v) {
    using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    while ((b.size() - 4) % sizeof(T) != 0) b.push_back(0);
    const U u = std::bit_cast<U>(v);
    for (std::size_t i = 0; i < sizeof(T); ++i)
      b.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
    return *this;
  }
};

Bytes state_cdr(std::uint32_t id, std::uint64_t seq) {
  Cdr c;
  c.put(id).put(seq).put(0.001 * static_cast<double>(seq)).put(std::int64_t{1000});
  c.put(1.0).put(2.0).put(0.5).put(0.7).put(-0.3);
  return c.b;
}

Bytes roster_cdr() {
  Cdr c;
  c.put(std::uint32_t{2});
  c.put(std::uint32_t{0}).put(std::uint32_t{0}).put(std::int32_t{-1});
  c.put(std::uint32_t{1}).put(std::uint32_t{1}).put(std::int32_t{0});
  c.put(0.01).put(std::uint8_t{1});
  return c.b;
}

Bytes slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Three chunks of 6 messages (roster, then states of robots 0 and 1).
Bytes recording(mcap::Compression c, const fs::path& tmp) {
  {
    mcap::Writer w(tmp.string(), {.compression = c, .chunk_messages = 6});
    const auto roster =
        w.add_channel(w.add_schema("twr::Roster", "omgidl", {}), "twr/roster", "cdr");
    const auto st = w.add_schema("twr::RobotState", "omgidl", {'s'});
    const auto s0 = w.add_channel(st, "twr/0/state", "cdr");
    const auto s1 = w.add_channel(st, "twr/1/state", "cdr");
    for (std::uint32_t i = 0; i < 18; ++i) {
      const std::uint64_t t = 1'000'000 * i;
      if (i % 6 == 0) {
        w.write(roster, i, t, t, roster_cdr());
      } else {
        w.write(i % 2 ? s0 : s1, i, t, t, state_cdr(i % 2 ? 0 : 1, i / 2));
      }
    }
    w.close();
  }
  Bytes b = slurp(tmp);
  fs::remove(tmp);
  return b;
}

void put_le(Bytes& b, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

struct Out {
  fs::path dir;
  int n = 0;
  void write(const std::string& name, const Bytes& b) {
    std::ofstream out(dir / name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
    ++n;
  }
};

// The offsets of the data section's records, from the Header to the Data End.
std::vector<std::size_t> record_starts(const Bytes& b) {
  std::vector<std::size_t> at;
  std::size_t pos = 8;
  while (pos + 9 <= b.size()) {
    at.push_back(pos);
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(b[pos + 1 + i]) << (8 * i);
    if (b[pos] == mcap::kDataEnd) break;
    pos += 9 + len;
  }
  return at;
}

// A file of magic, Header and the given records (no Data End, no summary).
Bytes with_records(const std::vector<Bytes>& records) {
  Bytes b(mcap::kMagic, mcap::kMagic + 8);
  const Bytes h = mcap::record::header("", "twr_mcap_corpus");
  b.insert(b.end(), h.begin(), h.end());
  for (const Bytes& r : records) b.insert(b.end(), r.begin(), r.end());
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: twr_mcap_corpus DIR\n");
    return 2;
  }
  Out out{argv[1]};
  fs::create_directories(out.dir);
  const fs::path tmp = out.dir / ".tmp.mcap";
  const Bytes zstd = recording(mcap::Compression::kZstd, tmp);
  const Bytes lz4 = recording(mcap::Compression::kLz4, tmp);
  const Bytes none = recording(mcap::Compression::kNone, tmp);
  out.write("whole-zstd.mcap", zstd);
  out.write("whole-lz4.mcap", lz4);
  out.write("whole-none.mcap", none);

  // The Footer: summary_start at +9, summary_offset_start at +17, summary CRC at +25.
  const std::size_t footer = zstd.size() - 8 - 29;
  auto forged = [&](const std::string& name, std::uint64_t start, std::uint64_t offsets,
                    std::uint32_t crc) {
    Bytes b = zstd;
    if (start != 1) put_le(b, footer + 9, start, 8);
    if (offsets != 1) put_le(b, footer + 17, offsets, 8);
    put_le(b, footer + 25, crc, 4);
    out.write(name, b);
  };
  forged("refused-footer-summary-start-past-end.mcap", zstd.size() + 1000, 1, 0);
  forged("refused-footer-summary-start-2e63.mcap", std::uint64_t{1} << 63, 1, 0);
  forged("refused-footer-summary-start-in-data.mcap", 8, 0, 0);
  forged("refused-footer-offset-start-before-summary.mcap", 1, 9, 0);
  forged("refused-footer-offset-start-past-footer.mcap", 1, footer + 100, 0);
  forged("refused-footer-summary-crc.mcap", 1, 1, 0xDEADBEEF);

  // Chunks that claim more records than they can hold; and a record length of 2^64 - 1.
  const std::uint64_t tib = std::uint64_t{1} << 40;
  out.write("refused-chunk-huge-zstd.mcap",
            with_records({mcap::record::chunk(0, 0, tib, 0, "zstd", Bytes(40, 0x5A))}));
  out.write("refused-chunk-huge-lz4.mcap",
            with_records({mcap::record::chunk(0, 0, tib, 0, "lz4", Bytes(40, 0x5A))}));
  out.write("refused-chunk-huge-none.mcap",
            with_records({mcap::record::chunk(0, 0, tib, 0, "", Bytes(40, 0x5A))}));
  out.write("refused-chunk-unknown-compression.mcap",
            with_records({mcap::record::chunk(0, 0, 4, 0, "brotli", Bytes(4, 1))}));
  {
    Bytes b = with_records({mcap::record::data_end(0)});
    put_le(b, b.size() - 12, ~std::uint64_t{0}, 8);
    out.write("cut-record-length-2e64.mcap", b);
  }
  // Garbage as the only chunk's compressed data, a wrong CRC, an inner record's length.
  const Bytes inner = mcap::record::message({1, 0, 0, 0, state_cdr(0, 0)});
  out.write("refused-only-chunk-zstd-garbage.mcap",
            with_records({mcap::record::chunk(0, 0, 64, 0, "zstd", Bytes(24, 0xA7))}));
  out.write("refused-only-chunk-lz4-garbage.mcap",
            with_records({mcap::record::chunk(0, 0, 64, 0, "lz4", Bytes(24, 0xA7))}));
  out.write("refused-only-chunk-crc.mcap",
            with_records({mcap::record::chunk(0, 0, inner.size(), 0x1234, "", inner)}));
  {
    Bytes bad = inner;
    put_le(bad, 1, 1 << 30, 8);
    out.write("refused-only-chunk-inner-length.mcap",
              with_records({mcap::record::chunk(0, 0, bad.size(), 0, "", bad)}));
  }
  {
    // A Schema whose name claims 2^32 - 1 bytes.
    Bytes s = mcap::record::schema({1, "twr::RobotState", "omgidl", {}});
    put_le(s, 9 + 2, 0xFFFFFFFF, 4);
    out.write("refused-schema-name-length.mcap", with_records({s}));
  }
  {
    Bytes b = none;
    const auto starts = record_starts(b);
    put_le(b, starts.back() + 9, 0x0BADC0DE, 4);  // the Data End's CRC
    out.write("refused-data-end-crc.mcap", b);
  }
  out.write("refused-not-mcap.mcap", Bytes{'t', ',', 'r', 'o', 'b', 'o', 't', '\n'});

  // One bad chunk among three: its compressed data's first bytes (the frame's magic), or a
  // byte of an uncompressed chunk's records.
  auto middle_chunk = [&](const Bytes& whole) {
    std::vector<std::size_t> chunks;
    for (std::size_t at : record_starts(whole)) {
      if (whole[at] == mcap::kChunk) chunks.push_back(at);
    }
    return chunks.at(1);
  };
  struct Middle {
    const char* name;
    const Bytes* whole;
    std::size_t field;  // the length of the compression field
  };
  for (const Middle& m : {Middle{"skipped-middle-chunk-zstd.mcap", &zstd, 4},
                          Middle{"skipped-middle-chunk-lz4.mcap", &lz4, 3},
                          Middle{"skipped-middle-chunk-crc.mcap", &none, 0}}) {
    Bytes b = *m.whole;
    const std::size_t records = middle_chunk(b) + 9 + 28 + 4 + m.field + 8;
    // The frame's magic; a message's log time when uncompressed.
    for (std::size_t i = 0; i < 4; ++i) b.at(records + (m.field == 0 ? 20 : 0) + i) ^= 0xFF;
    out.write(m.name, b);
  }

  // Cut at every record boundary of the data section, and 5 bytes into each record.
  for (std::size_t at : record_starts(zstd)) {
    out.write("cut-at-" + std::to_string(at) + ".mcap",
              Bytes(zstd.begin(), zstd.begin() + static_cast<long>(at)));
    out.write("cut-at-" + std::to_string(at + 5) + ".mcap",
              Bytes(zstd.begin(), zstd.begin() + static_cast<long>(at + 5)));
  }
  out.write("cut-in-summary.mcap",
            Bytes(zstd.begin(), zstd.begin() + static_cast<long>(footer - 20)));
  out.write("refused-cut-in-magic.mcap", Bytes(zstd.begin(), zstd.begin() + 5));

  out.write("cdr-state.bin", state_cdr(1, 7));
  out.write("cdr-roster.bin", roster_cdr());
  {
    Bytes r = roster_cdr();
    put_le(r, 4, 0xFFFFFFFF, 4);  // the robots' count
    out.write("cdr-roster-count-2e32.bin", r);
  }
  std::printf("twr_mcap_corpus: %d files in %s\n", out.n, out.dir.c_str());
  return 0;
}
