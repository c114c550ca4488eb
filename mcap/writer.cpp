// writer.cpp: mcap::Writer (mcap.hpp).
#include <algorithm>
#include <stdexcept>

#include "mcap/mcap.hpp"

namespace twr::mcap {

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_.reset(std::fopen(path.c_str(), "wb"));
  if (!file_) throw std::runtime_error("mcap: cannot open '" + path + "' for writing");
  put(kMagic);
  put(record::header(options_.profile, options_.library));
  std::fflush(file_.get());
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // a destructor reports nothing; close() is the checked path
  }
}

void Writer::put(std::span<const std::uint8_t> bytes) {
  if (!file_) throw std::runtime_error("mcap: '" + path_ + "' is closed");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size()) {
    throw std::runtime_error("mcap: writing '" + path_ + "' failed");
  }
  // Every byte before the Data End (magic and Header included) is in the data CRC.
  if (!in_summary_) data_crc_ = crc32(bytes, data_crc_);
  offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, Bytes data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::move(name), std::move(encoding),
           std::move(data)};
  const Bytes r = record::schema(s);
  open_.records_before.insert(open_.records_before.end(), r.begin(), r.end());
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic,
                                  std::string message_encoding,
                                  std::map<std::string, std::string> metadata) {
  if (schema_id == 0 || schema_id > schemas_.size()) {
    throw std::invalid_argument("mcap: channel '" + topic + "' names schema " +
                                std::to_string(schema_id) + ", which was not added");
  }
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, std::move(topic),
            std::move(message_encoding), std::move(metadata)};
  const Bytes r = record::channel(c);
  open_.records_before.insert(open_.records_before.end(), r.begin(), r.end());
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, std::span<const std::uint8_t> data) {
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("mcap: message on channel " + std::to_string(channel_id) +
                                ", which was not added");
  }
  if (open_.messages == 0) {
    open_.start = open_.end = log_time;
  } else {
    open_.start = std::min(open_.start, log_time);
    open_.end = std::max(open_.end, log_time);
  }
  open_.index[channel_id].emplace_back(log_time, open_.records.size());
  const Bytes r = record::message(
      Message{channel_id, sequence, log_time, publish_time, Bytes(data.begin(), data.end())});
  open_.records.insert(open_.records.end(), r.begin(), r.end());
  ++open_.messages;
  if (stats_.message_count == 0) {
    stats_.message_start_time = stats_.message_end_time = log_time;
  } else {
    stats_.message_start_time = std::min(stats_.message_start_time, log_time);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (options_.flush_when_full && chunk_full()) flush_chunk();
}

bool Writer::chunk_full() const {
  return open_.records.size() >= options_.chunk_bytes ||
         (options_.chunk_messages != 0 && open_.messages >= options_.chunk_messages);
}

PendingChunk Writer::take_chunk() {
  PendingChunk out = std::move(open_);
  open_ = PendingChunk{};
  return out;
}

void Writer::write_chunk(PendingChunk c) {
  if (!file_) throw std::runtime_error("mcap: '" + path_ + "' is closed");
  put(c.records_before);
  if (c.messages != 0) {
    const Bytes body = compress(options_.compression, c.records);
    const Bytes r = record::chunk(c.start, c.end, c.records.size(), crc32(c.records),
                                  compression_field(options_.compression), body);
    ChunkIndex ci;
    ci.message_start_time = c.start;
    ci.message_end_time = c.end;
    ci.chunk_start_offset = offset_;
    ci.chunk_length = r.size();
    ci.compression = std::string(compression_field(options_.compression));
    ci.compressed_size = body.size();
    ci.uncompressed_size = c.records.size();
    put(r);
    const std::uint64_t indexes_start = offset_;
    for (const auto& [id, entries] : c.index) {
      const Bytes mi = record::message_index(id, entries);
      ci.message_index_offsets[id] = offset_;
      put(mi);
    }
    ci.message_index_length = offset_ - indexes_start;
    chunk_indexes_.push_back(std::move(ci));
  }
  if (std::fflush(file_.get()) != 0) {
    throw std::runtime_error("mcap: writing '" + path_ + "' failed");
  }
}

void Writer::close() {
  if (!file_) return;
  flush_chunk();
  in_summary_ = true;
  put(record::data_end(data_crc_));
  const std::uint64_t summary_start = offset_;
  std::uint32_t crc = 0;
  auto put_summary = [&](const Bytes& r) {
    crc = crc32(r, crc);
    put(r);
  };
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, auto&& write_records) {
    const std::uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.push_back({opcode, start, offset_ - start});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) put_summary(record::schema(s));
  });
  group(kChannel, [&] {
    for (const auto& c : channels_) put_summary(record::channel(c));
  });
  group(kChunkIndex, [&] {
    for (const auto& ci : chunk_indexes_) put_summary(record::chunk_index(ci));
  });
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats_.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
  group(kStatistics, [&] { put_summary(record::statistics(stats_)); });
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) put_summary(record::summary_offset(g.opcode, g.start, g.length));
  // The summary CRC runs up to and including the Footer's summary_offset_start field.
  Bytes f = record::footer(summary_start, summary_offset_start, 0);
  crc = crc32(std::span(f).first(f.size() - 4), crc);
  f = record::footer(summary_start, summary_offset_start, crc);
  put(f);
  put(kMagic);
  const bool bad = std::ferror(file_.get()) != 0;
  if (std::fclose(file_.release()) != 0 || bad) {
    throw std::runtime_error("mcap: writing '" + path_ + "' failed");
  }
}

}  // namespace twr::mcap
