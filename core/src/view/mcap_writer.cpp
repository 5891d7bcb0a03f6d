#include "view/mcap_writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "haptel/sdk/output_file.hpp"
#include "view/mcap_format.hpp"

namespace haptel::view {

using mcap::Out;

McapWriter::McapWriter(const std::string& path) : McapWriter(path, Options{}) {}

McapWriter::McapWriter(const std::string& path, Options options) : path_(path), options_(options) {
  try {
    file_ = sdk::open_output_file(path);
  } catch (const sdk::OutputFileError& e) {
    throw McapError(std::string("mcap: ") + e.what());
  }
  std::string b(mcap::kMagic.begin(), mcap::kMagic.end());
  Out o{b};
  const std::size_t at = mcap::begin_record(o, mcap::kHeader);
  o.str("");  // no well-known profile: JSON messages with JSON Schemas
  o.str("haptel");
  mcap::end_record(o, at);
  write(b);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // a destructor cannot report it; close() explicitly to know
  }
  if (file_) std::fclose(file_);
}

void McapWriter::write(const std::string& bytes) {
  if (!file_) throw McapError("mcap: " + path_ + ": the file is closed");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw McapError("mcap: " + path_ + ": cannot write: " + std::strerror(errno));
  offset_ += bytes.size();
}

void McapWriter::advertise(const std::vector<Channel>& channels) {
  std::map<std::string, uint16_t> schema_ids;  // channels of one schema share its record
  for (const Channel& c : channels) {
    if (c.id == 0 || c.id > 0xffff) throw McapError("mcap: channel id " + std::to_string(c.id) + " out of range");
    auto [it, added] = schema_ids.emplace(c.schema_name, static_cast<uint16_t>(schema_ids.size() + 1));
    if (added) {
      Out o{schemas_};
      const std::size_t at = mcap::begin_record(o, mcap::kSchema);
      o.u16(it->second);
      o.str(c.schema_name);
      o.str("jsonschema");
      o.str(c.schema_json);  // uint32 length-prefixed bytes
      mcap::end_record(o, at);
      ++schema_count_;
    }
    Out o{channel_records_};
    const std::size_t at = mcap::begin_record(o, mcap::kChannel);
    o.u16(static_cast<uint16_t>(c.id));
    o.u16(it->second);
    o.str(c.topic);
    o.str("json");
    o.u32(0);  // no metadata
    mcap::end_record(o, at);
    ++channel_count_;
    per_channel_[static_cast<uint16_t>(c.id)] = 0;
  }
  write(schemas_ + channel_records_);
}

void McapWriter::publish(uint32_t channel_id, uint64_t log_time_ns, std::string_view json) {
  if (closed_) return;
  const auto id = static_cast<uint16_t>(channel_id);
  if (chunk_.empty()) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
    chunk_opened_ = std::chrono::steady_clock::now();
  }
  chunk_messages_[id].emplace_back(log_time_ns, chunk_.size());
  Out o{chunk_};
  const std::size_t at = mcap::begin_record(o, mcap::kMessage);
  o.u16(id);
  o.u32(sequence_[id]++);
  o.u64(log_time_ns);
  o.u64(log_time_ns);  // published when recorded
  o.bytes(json);
  mcap::end_record(o, at);
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  if (message_count_ == 0) start_time_ = end_time_ = log_time_ns;
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  ++message_count_;
  ++per_channel_[id];
  const double age_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk_opened_).count();
  if (chunk_.size() >= options_.chunk_bytes || age_s >= options_.flush_period_s) flush_chunk();
}

// The open chunk, compressed, with its message indexes after it: one write.
void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  std::string compressed(ZSTD_compressBound(chunk_.size()), '\0');
  const std::size_t n =
      ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
  if (ZSTD_isError(n)) throw McapError(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
  compressed.resize(n);

  std::string b;
  Out o{b};
  const std::size_t at = mcap::begin_record(o, mcap::kChunk);
  o.u64(chunk_start_time_);
  o.u64(chunk_end_time_);
  o.u64(chunk_.size());
  o.u32(mcap::crc32(0, chunk_.data(), chunk_.size()));
  o.str("zstd");
  o.u64(compressed.size());
  o.bytes(compressed);
  mcap::end_record(o, at);
  ChunkIndex index{chunk_start_time_, chunk_end_time_, offset_, b.size(), {}, 0, compressed.size(), chunk_.size()};
  const std::size_t indexes_start = b.size();
  for (const auto& [id, entries] : chunk_messages_) {
    index.message_index_offsets[id] = offset_ + b.size();
    const std::size_t rec = mcap::begin_record(o, mcap::kMessageIndex);
    o.u16(id);
    o.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      o.u64(t);
      o.u64(off);
    }
    mcap::end_record(o, rec);
  }
  index.message_index_length = b.size() - indexes_start;
  write(b);  // unbuffered (open_output_file): the chunk is on disk when this returns
  chunk_index_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_.clear();
}

std::string McapWriter::summary_records(uint64_t summary_start, std::vector<std::string>& offsets) const {
  std::string b;
  Out o{b};
  auto group = [&](uint8_t opcode, std::size_t from) {
    if (b.size() == from) return;
    std::string rec;
    Out r{rec};
    const std::size_t at = mcap::begin_record(r, mcap::kSummaryOffset);
    r.u8(opcode);
    r.u64(summary_start + from);
    r.u64(b.size() - from);
    mcap::end_record(r, at);
    offsets.push_back(rec);
  };
  std::size_t from = b.size();
  o.bytes(schemas_);
  group(mcap::kSchema, from);
  from = b.size();
  o.bytes(channel_records_);
  group(mcap::kChannel, from);
  from = b.size();
  const std::size_t at = mcap::begin_record(o, mcap::kStatistics);
  o.u64(message_count_);
  o.u16(static_cast<uint16_t>(schema_count_));
  o.u32(channel_count_);
  o.u32(0);  // attachments
  o.u32(0);  // metadata
  o.u32(static_cast<uint32_t>(chunk_index_.size()));
  o.u64(start_time_);
  o.u64(end_time_);
  o.u32(static_cast<uint32_t>(per_channel_.size() * 10));
  for (const auto& [id, n] : per_channel_) {
    o.u16(id);
    o.u64(n);
  }
  mcap::end_record(o, at);
  group(mcap::kStatistics, from);
  from = b.size();
  for (const ChunkIndex& c : chunk_index_) {
    const std::size_t rec = mcap::begin_record(o, mcap::kChunkIndex);
    o.u64(c.start_time);
    o.u64(c.end_time);
    o.u64(c.offset);
    o.u64(c.length);
    o.u32(static_cast<uint32_t>(c.message_index_offsets.size() * 10));
    for (const auto& [id, off] : c.message_index_offsets) {
      o.u16(id);
      o.u64(off);
    }
    o.u64(c.message_index_length);
    o.str("zstd");
    o.u64(c.compressed_size);
    o.u64(c.uncompressed_size);
    mcap::end_record(o, rec);
  }
  group(mcap::kChunkIndex, from);
  return b;
}

void McapWriter::close() {
  if (closed_ || !file_) return;
  closed_ = true;
  flush_chunk();
  std::string b;
  Out o{b};
  std::size_t at = mcap::begin_record(o, mcap::kDataEnd);
  o.u32(0);
  mcap::end_record(o, at);
  const uint64_t summary_start = offset_ + b.size();
  std::vector<std::string> offsets;
  const std::string summary = summary_records(summary_start, offsets);
  o.bytes(summary);
  const uint64_t summary_offset_start = offset_ + b.size();
  for (const std::string& rec : offsets) o.bytes(rec);
  const std::size_t crc_from = static_cast<std::size_t>(summary_start - offset_);
  o.u8(mcap::kFooter);
  o.u64(8 + 8 + 4);  // the footer's length is fixed: written before the CRC that covers it
  o.u64(summary_start);
  o.u64(summary_offset_start);
  // The summary's CRC covers the summary, the summary offsets and the footer up to this field.
  o.u32(mcap::crc32(0, b.data() + crc_from, b.size() - crc_from));
  o.bytes(std::string_view(reinterpret_cast<const char*>(mcap::kMagic.data()), mcap::kMagic.size()));
  write(b);
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw McapError("mcap: " + path_ + ": cannot close: " + std::strerror(errno));
}

}  // namespace haptel::view
