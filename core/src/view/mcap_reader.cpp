#include "view/mcap_reader.hpp"

#include <zstd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "view/mcap_format.hpp"

namespace haptel::view {

namespace {

constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 31;  // a larger chunk is not one haptel can hold

// Bounds-checked little-endian fields of one record's content.
class In {
 public:
  In(std::string_view bytes, const std::string& where) : b_(bytes), where_(where) {}
  uint8_t u8() { return static_cast<uint8_t>(take(1)[0]); }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  uint64_t u64() { return le(8); }
  std::string_view str() { return take(u32()); }
  std::string_view bytes(uint64_t n) { return take(n); }
  std::string_view rest() { return take(b_.size() - at_); }
  bool done() const { return at_ == b_.size(); }

 private:
  std::string_view take(uint64_t n) {
    if (n > b_.size() - at_) throw McapError(where_ + ": a field runs past the end of its record");
    const std::string_view out = b_.substr(at_, n);
    at_ += n;
    return out;
  }
  uint64_t le(int n) {
    const std::string_view s = take(static_cast<uint64_t>(n));
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(s[static_cast<std::size_t>(i)]);
    return v;
  }
  std::string_view b_;
  std::size_t at_ = 0;
  const std::string& where_;
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
struct DctxFree {
  void operator()(ZSTD_DCtx* c) const { ZSTD_freeDCtx(c); }
};

class Reader {
 public:
  Reader(const std::string& path, const std::function<void(const McapChannel&, const McapMessage&)>& on_message)
      : path_(path), on_message_(on_message) {}

  McapFileInfo run();

 private:
  // Reads n bytes; false (nothing consumed beyond the file) when the file ends first.
  bool read(std::string& out, uint64_t n);
  void record(uint8_t opcode, std::string_view content, uint64_t offset, bool in_chunk);
  void chunk(In& in, uint64_t offset);
  std::string where(uint64_t offset) const { return path_ + ": record at byte " + std::to_string(offset); }

  const std::string& path_;
  const std::function<void(const McapChannel&, const McapMessage&)>& on_message_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::unique_ptr<ZSTD_DCtx, DctxFree> zstd_{ZSTD_createDCtx()};  // one for every chunk
  uint64_t size_ = 0, offset_ = 0;
  bool in_summary_ = false;
  McapFileInfo info_;
};

bool Reader::read(std::string& out, uint64_t n) {
  if (n > size_ - offset_) return false;
  out.resize(n);
  if (n > 0 && std::fread(out.data(), 1, n, file_.get()) != n)
    throw McapError(path_ + ": cannot read: " + std::strerror(errno));
  offset_ += n;
  return true;
}

McapFileInfo Reader::run() {
  file_.reset(std::fopen(path_.c_str(), "rb"));
  if (!file_) throw McapError(path_ + ": cannot open: " + std::strerror(errno));
  if (std::fseek(file_.get(), 0, SEEK_END) != 0) throw McapError(path_ + ": cannot seek (not a regular file?)");
  size_ = static_cast<uint64_t>(std::ftell(file_.get()));
  std::rewind(file_.get());
  std::string magic, prefix, content;
  if (!read(magic, mcap::kMagic.size()) || std::memcmp(magic.data(), mcap::kMagic.data(), magic.size()) != 0)
    throw McapError(path_ + ": not an MCAP file (no MCAP magic at its start)");
  for (;;) {
    const uint64_t record_offset = offset_;
    if (offset_ == size_) {
      info_.cut = "the file ends after byte " + std::to_string(size_) + " between records, before its footer";
      return info_;
    }
    if (!read(prefix, mcap::kRecordPrefix)) break;
    In p(prefix, path_);
    const uint8_t opcode = p.u8();
    const uint64_t length = p.u64();
    if (!read(content, length)) {
      char what[160];
      std::snprintf(what, sizeof what, "inside a record (opcode 0x%02x, %llu bytes from byte %llu)", opcode,
                    static_cast<unsigned long long>(length), static_cast<unsigned long long>(record_offset));
      info_.cut = "the file ends at byte " + std::to_string(size_) + " " + what;
      return info_;
    }
    if (opcode == mcap::kFooter) {
      std::string tail;
      if (!read(tail, mcap::kMagic.size())) {
        info_.cut = "the file ends at byte " + std::to_string(size_) + " inside its closing magic";
        return info_;
      }
      if (std::memcmp(tail.data(), mcap::kMagic.data(), tail.size()) != 0)
        throw McapError(path_ + ": no closing MCAP magic after the footer");
      info_.complete = true;
      return info_;
    }
    record(opcode, content, record_offset, false);
  }
  info_.cut = "the file ends at byte " + std::to_string(size_) + " inside a record's opcode and length";
  return info_;
}

void Reader::record(uint8_t opcode, std::string_view content, uint64_t offset, bool in_chunk) {
  const std::string at = where(offset);
  In in(content, at);
  switch (opcode) {
    case mcap::kHeader:
      info_.profile = in.str();
      info_.library = in.str();
      break;
    case mcap::kSchema: {
      McapSchema s;
      s.id = in.u16();
      s.name = in.str();
      s.encoding = in.str();
      s.data = in.str();
      if (s.id != 0) info_.schemas[s.id] = std::move(s);
      break;
    }
    case mcap::kChannel: {
      McapChannel c;
      c.id = in.u16();
      c.schema_id = in.u16();
      c.topic = in.str();
      c.message_encoding = in.str();
      info_.channels[c.id] = std::move(c);
      break;
    }
    case mcap::kMessage: {
      if (in_summary_) break;
      McapMessage m;
      m.channel_id = in.u16();
      m.sequence = in.u32();
      m.log_time_ns = in.u64();
      m.publish_time_ns = in.u64();
      m.data = in.rest();
      const auto channel = info_.channels.find(m.channel_id);
      if (channel == info_.channels.end())
        throw McapError(at + ": a message on channel " + std::to_string(m.channel_id) + " before its Channel record");
      // A camera's frames may come after later view frames (a --fast run): the span, not the file order.
      info_.first_log_time_ns = info_.messages == 0 ? m.log_time_ns : std::min(info_.first_log_time_ns, m.log_time_ns);
      info_.last_log_time_ns = std::max(info_.last_log_time_ns, m.log_time_ns);
      ++info_.messages;
      ++info_.messages_per_channel[m.channel_id];
      if (on_message_) on_message_(channel->second, m);
      break;
    }
    case mcap::kChunk:
      if (in_chunk) throw McapError(at + ": a chunk inside a chunk");
      chunk(in, offset);
      break;
    case mcap::kDataEnd:
      in_summary_ = true;
      break;
    default:
      break;  // indexes, statistics, attachments, metadata: a sequential reader needs none of them
  }
}

void Reader::chunk(In& in, uint64_t offset) {
  const std::string at = where(offset) + " (chunk)";
  in.u64();  // message start and end time
  in.u64();
  const uint64_t uncompressed_size = in.u64();
  const uint32_t crc = in.u32();
  const std::string compression(in.str());
  const std::string_view records = in.bytes(in.u64());
  if (uncompressed_size > kMaxChunkBytes) throw McapError(at + ": " + std::to_string(uncompressed_size) + " bytes");
  std::string data;
  if (compression.empty()) {
    data.assign(records);
  } else if (compression == "zstd") {
    // A frame that states its size (every writer's we know) must agree before anything is allocated.
    const unsigned long long stated = ZSTD_getFrameContentSize(records.data(), records.size());
    if (stated == ZSTD_CONTENTSIZE_ERROR) throw McapError(at + ": not a zstd frame");
    if (stated != ZSTD_CONTENTSIZE_UNKNOWN && stated != uncompressed_size)
      throw McapError(at + ": the chunk says " + std::to_string(uncompressed_size) +
                      " bytes uncompressed, its zstd frame " + std::to_string(stated));
    data.resize(uncompressed_size);
    if (!zstd_) throw McapError(at + ": zstd: out of memory");
    const std::size_t n = ZSTD_decompressDCtx(zstd_.get(), data.data(), data.size(), records.data(), records.size());
    if (ZSTD_isError(n)) throw McapError(at + ": zstd: " + ZSTD_getErrorName(n));
    data.resize(n);
  } else {
    throw McapError(at + ": compression '" + compression + "' is not supported (zstd or none)");
  }
  if (data.size() != uncompressed_size)
    throw McapError(at + ": " + std::to_string(data.size()) + " bytes uncompressed, the chunk says " +
                    std::to_string(uncompressed_size));
  if (crc != 0 && mcap::crc32(0, data.data(), data.size()) != crc) throw McapError(at + ": CRC mismatch");
  ++info_.chunks;
  In inner(data, at);
  while (!inner.done()) {
    const uint8_t opcode = inner.u8();
    const std::string_view content = inner.bytes(inner.u64());
    record(opcode, content, offset, true);
  }
}

}  // namespace

McapFileInfo read_mcap(const std::string& path,
                       const std::function<void(const McapChannel&, const McapMessage&)>& on_message) {
  return Reader(path, on_message).run();
}

}  // namespace haptel::view
