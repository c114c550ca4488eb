// recorder.hpp: a convoy's samples into an MCAP file (thread-safe; no DDS). One channel
// per topic (message encoding "cdr", the sample's serialized bytes), one schema per type
// (encoding "omgidl": the text of idl/twr.idl; name: the type's fully qualified name, e.g.
// "twr::RobotState"). Log time: when record() is called (the receive time, CLOCK_MONOTONIC
// [ns]); publish time: the sample's own stamp where it has one, else the log time.
//
// record() only appends to the open chunk (it runs on DDS listener threads); tick(), from
// the program's main loop, closes the chunk once it is chunk_ns old or holds
// chunk_messages messages, and compresses and writes it without holding up record(). A
// recorder killed with SIGKILL loses at most the open chunk; close() (on SIGINT, SIGTERM or
// the end of the run) writes it, the summary and the Footer. The first failed write (a full
// disk) is reported on stderr at once, with its errno; nothing is written after it, and the
// file is cut back to its last complete chunk, as a SIGKILL would have left it.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "mcap/mcap.hpp"

namespace twr::recording {

struct RecorderOptions {
  mcap::Compression compression = mcap::Compression::kZstd;
  std::int64_t chunk_ns = 100'000'000;  // a chunk is closed once this old [ns]
  std::size_t chunk_messages = 2000;    // ...or once it holds this many messages
};

class Recorder {
 public:
  using Clock = std::function<std::int64_t()>;
  // Creates `path`; throws std::runtime_error naming it.
  Recorder(const std::string& path, RecorderOptions options, Clock clock);
  // close(), if not called yet; a failed write is then only said on stderr.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  // Records one sample of `topic` (type `type_name`, e.g. "twr::RobotState"). Never
  // throws (a failed write of a chunk, in tick(), is said at once and again by close()).
  void record(const std::string& topic, const std::string& type_name,
              std::span<const std::uint8_t> cdr, std::optional<std::int64_t> publish_ns);
  // Closes, compresses and writes the open chunk if it is due (call every ~50 ms).
  void tick();
  // Writes the summary and the Footer; records offered later are dropped. Throws
  // std::runtime_error naming the file and the errno if any write failed (on every call).
  void close();
  std::uint64_t messages() const;

 private:
  // Remembers and reports a failed write, stops writing and cuts the file back to
  // good_bytes_ (mutex_ held).
  void fail_locked(std::string what);

  mutable std::mutex mutex_;  // the open chunk (record(), the take in tick())
  std::mutex io_mutex_;       // the file (the write in tick(), close())
  RecorderOptions options_;
  Clock clock_;
  std::optional<mcap::Writer> writer_;
  std::string path_, error_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::optional<std::int64_t> chunk_opened_ns_;
  std::int64_t last_log_ns_ = 0;
  std::uint64_t messages_ = 0;
  std::uintmax_t good_bytes_ = 0;  // the file's size after its last complete chunk
};

}  // namespace twr::recording
