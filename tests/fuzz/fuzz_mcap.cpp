// libFuzzer target: the MCAP reader and the CDR view. The input is a file's bytes, read
// as a whole file and as its summary; every message's data and the input itself go
// through the CDR view's decoders. The reader either returns or throws a
// std::runtime_error that names the file; anything else (another exception, a crash, an
// allocation beyond the fuzzer's limit) is a finding.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "mcap/mcap.hpp"
#include "recording/cdr_view.hpp"

namespace {

const std::string kName = "fuzz-input.mcap";

void require(bool ok) {
  if (!ok) __builtin_trap();
}

void decode(std::span<const std::uint8_t> cdr) {
  if (const auto s = twr::recording::decode_state(cdr)) require(cdr.size() >= 4 + 72);
  if (const auto c = twr::recording::decode_command(cdr)) require(cdr.size() >= 4 + 88);
  if (const auto r = twr::recording::decode_roster(cdr)) require(r->robots.size() <= 256);
}

template <class Read>
void expect_returns_or_names_the_file(Read read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    require(std::string(e.what()).find("'" + kName + "'") != std::string::npos);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  decode(bytes);
  expect_returns_or_names_the_file([&] {
    const twr::mcap::File f = twr::mcap::read_bytes(bytes, kName);
    require(f.complete == (f.cut.empty() && f.skipped.empty()));
    for (const twr::mcap::Message& m : f.messages) decode(m.data);
  });
  expect_returns_or_names_the_file([&] { twr::mcap::read_summary_bytes(bytes, kName); });
  return 0;
}
