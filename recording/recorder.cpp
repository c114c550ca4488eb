#include "recording/recorder.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <twr_idl_text.hpp>

namespace twr::recording {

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
  try {
    writer_->write_chunk(std::move(chunk));
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    error_ = e.what();
  }
}

void Recorder::close() {
  std::lock_guard io(io_mutex_);
  std::lock_guard lock(mutex_);
  if (!writer_) return;
  try {
    if (error_.empty()) writer_->close();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  writer_.reset();
  if (!error_.empty())
    throw std::runtime_error("--mcap: writing '" + path_ + "' failed: " + error_);
}

std::uint64_t Recorder::messages() const {
  std::lock_guard lock(mutex_);
  return messages_;
}

}  // namespace twr::recording
