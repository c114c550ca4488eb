#include "recording/recorder.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <twr_idl_text.hpp>

namespace twr::recording {

namespace {

// What a failed write of the file threw, with the errno it left.
std::string with_errno(const std::exception& e, int err) {
  std::string what = e.what();
  if (err != 0) what += ": " + std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
  return what;
}

}  // namespace

Recorder::Recorder(const std::string& path, RecorderOptions options, Clock clock)
    : options_(options), clock_(std::move(clock)), path_(path) {
  try {
    writer_.emplace(path, mcap::WriterOptions{.compression = options.compression,
                                              .chunk_bytes = 4 << 20,
                                              .chunk_messages = options.chunk_messages,
                                              .profile = "",
                                              .library = "twr-convoy",
                                              .flush_when_full = false});
  } catch (const std::exception& e) {
    throw std::runtime_error("--mcap: cannot open '" + path + "' for writing (" + e.what() + ")");
  }
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) good_bytes_ = size;
}

Recorder::~Recorder() {
  try {
    close();
  } catch (const std::exception&) {  // said on stderr when it failed (fail_locked)
  }
}

void Recorder::fail_locked(std::string what) {
  error_ = std::move(what);
  std::fprintf(stderr,
               "recording: error: writing '%s' failed: %s; recording stopped after %llu messages, "
               "the file ends at its last complete chunk (%llu bytes)\n",
               path_.c_str(), error_.c_str(), static_cast<unsigned long long>(messages_),
               static_cast<unsigned long long>(good_bytes_));
  std::fflush(stderr);
  // Nothing more is written: the writer's own close (in its destructor) may still append,
  // and the cut takes the file back to its last complete chunk.
  writer_.reset();
  std::error_code ec;
  std::filesystem::resize_file(path_, good_bytes_, ec);
}

void Recorder::record(const std::string& topic, const std::string& type_name,
                      std::span<const std::uint8_t> cdr, std::optional<std::int64_t> publish_ns) {
  std::lock_guard lock(mutex_);
  if (!writer_ || !error_.empty()) return;
  // Log times never go back (two listener threads may call in either order).
  const std::int64_t now = std::max(clock_(), last_log_ns_);
  last_log_ns_ = now;
  try {
    auto ch = channels_.find(topic);
    if (ch == channels_.end()) {
      auto sc = schemas_.find(type_name);
      if (sc == schemas_.end()) {
        const std::uint16_t id = writer_->add_schema(
            type_name, "omgidl", mcap::Bytes(kIdlText, kIdlText + std::strlen(kIdlText)));
        sc = schemas_.emplace(type_name, id).first;
      }
      ch = channels_.emplace(topic, writer_->add_channel(sc->second, topic, "cdr")).first;
    }
    if (writer_->open_chunk_messages() == 0) chunk_opened_ns_ = now;
    const std::int64_t pub = publish_ns.value_or(now);
    writer_->write(ch->second, sequence_[ch->second]++, static_cast<std::uint64_t>(now),
                   static_cast<std::uint64_t>(std::max<std::int64_t>(pub, 0)), cdr);
    ++messages_;
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void Recorder::tick() {
  std::lock_guard io(io_mutex_);
  mcap::PendingChunk chunk;
  {
    std::lock_guard lock(mutex_);
    if (!writer_ || !error_.empty() || !chunk_opened_ns_) return;
    if (clock_() - *chunk_opened_ns_ < options_.chunk_ns && !writer_->chunk_full()) return;
    chunk = writer_->take_chunk();
    chunk_opened_ns_.reset();
  }
  errno = 0;
  try {
    writer_->write_chunk(std::move(chunk));
  } catch (const std::exception& e) {
    const int err = errno;
    std::lock_guard lock(mutex_);
    fail_locked(with_errno(e, err));
    return;
  }
  std::error_code ec;  // written and flushed: the file's size is its whole chunks
  const std::uintmax_t size = std::filesystem::file_size(path_, ec);
  if (!ec) good_bytes_ = size;
}

void Recorder::close() {
  std::lock_guard io(io_mutex_);
  std::lock_guard lock(mutex_);
  if (writer_) {
    errno = 0;
    try {
      writer_->close();
      writer_.reset();
    } catch (const std::exception& e) {
      fail_locked(with_errno(e, errno));
    }
  }
  if (!error_.empty())
    throw std::runtime_error("--mcap: writing '" + path_ + "' failed: " + error_);
}

std::uint64_t Recorder::messages() const {
  std::lock_guard lock(mutex_);
  return messages_;
}

}  // namespace twr::recording
