#include "wmr/telemetry/mcap.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <utility>

namespace wmr::telemetry {

namespace {

static_assert(std::endian::native == std::endian::little, "MCAP is little endian");

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// The fields of one record, in the spec's serialization (little endian, u32-prefixed strings).
class Fields {
 public:
  template <class T>
  Fields& num(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s_.append(b, sizeof(T));
    return *this;
  }
  Fields& str(std::string_view v) {
    num(static_cast<std::uint32_t>(v.size()));
    s_.append(v);
    return *this;
  }
  Fields& raw(std::string_view v) {
    s_.append(v);
    return *this;
  }
  Fields& map(const std::map<std::string, std::string>& m) {
    Fields inner;
    for (const auto& [k, v] : m) inner.str(k).str(v);
    return str(inner.s_);  // byte length, then the entries
  }
  [[nodiscard]] const std::string& bytes() const { return s_; }

 private:
  std::string s_;
};

/// `<opcode><u64 content length><content>`.
std::string record(Op op, const Fields& f) {
  Fields r;
  r.num(static_cast<std::uint8_t>(op)).num(static_cast<std::uint64_t>(f.bytes().size()));
  return r.bytes() + f.bytes();
}

std::string schema_record(std::uint16_t id, std::string_view name, std::string_view encoding,
                          std::string_view data) {
  return record(kSchema, Fields().num(id).str(name).str(encoding).str(data));
}

std::string channel_record(std::uint16_t id, std::uint16_t schema, std::string_view topic,
                           std::string_view encoding,
                           const std::map<std::string, std::string>& metadata) {
  return record(kChannel, Fields().num(id).num(schema).str(topic).str(encoding).map(metadata));
}

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const char ch : bytes) {
    crc = kCrcTable[(crc ^ static_cast<std::uint8_t>(ch)) & 0xFFU] ^ (crc >> 8);
  }
  return ~crc;
}

McapWriter::McapWriter(const std::filesystem::path& path, McapOptions options, bool overwrite)
    : path_(path), options_(std::move(options)) {
  if (options_.chunk_bytes == 0) {
    throw std::invalid_argument("MCAP chunk size 0: expected at least 1 byte");
  }
  if (!overwrite && std::filesystem::exists(path_)) {
    throw McapError(path_.string() + ": exists; choose another name or remove it first");
  }
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) fail("cannot create it");
  emit(kMagic);
  emit(record(kHeader, Fields().str(options_.profile).str(options_.library)));
}

McapWriter::~McapWriter() {
  if (file_ == nullptr) return;
  try {
    close();
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): close() is the checked path
  }
}

void McapWriter::fail(const std::string& what) const {
  throw McapError(path_.string() + ": " + what +
                  (errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string()));
}

void McapWriter::emit(std::string_view bytes) {
  if (file_ == nullptr) throw McapError(path_.string() + ": written after close()");
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("write failed");
  offset_ += bytes.size();
  crc_ = crc32(bytes, crc_);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  if (schemas_.size() >= 0xFFFE) throw std::length_error("MCAP: more than 65534 schemas");
  schemas_.push_back({std::string(name), std::string(encoding), std::string(data)});
  schema_in_chunk_.push_back(false);
  return static_cast<std::uint16_t>(schemas_.size());
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("MCAP channel '" + std::string(topic) + "': schema id " +
                                std::to_string(schema_id) + " was not added");
  }
  if (channels_.size() >= 0xFFFF) throw std::length_error("MCAP: more than 65535 channels");
  channels_.push_back({schema_id, std::string(topic), std::string(message_encoding), metadata});
  return static_cast<std::uint16_t>(channels_.size() - 1);
}

void McapWriter::add_metadata(std::string_view name,
                              const std::map<std::string, std::string>& metadata) {
  metadata_.emplace_back(std::string(name), metadata);
}

void McapWriter::write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, std::span<const std::uint8_t> data) {
  if (channel >= channels_.size()) {
    throw std::invalid_argument("MCAP message on channel " + std::to_string(channel) +
                                ": no such channel (" + std::to_string(channels_.size()) +
                                " added)");
  }
  Channel& c = channels_[channel];
  if (!c.in_chunk) {  // the first message of the channel in this chunk: its records first
    if (c.schema_id != 0 && !schema_in_chunk_[c.schema_id - 1]) {
      const Schema& s = schemas_[c.schema_id - 1];
      chunk_ += schema_record(c.schema_id, s.name, s.encoding, s.data);
      schema_in_chunk_[c.schema_id - 1] = true;
    }
    chunk_ += channel_record(channel, c.schema_id, c.topic, c.encoding, c.metadata);
    c.in_chunk = true;
  }
  const bool first_in_chunk = chunk_index_.empty();
  chunk_index_[channel].emplace_back(log_time, chunk_.size());
  Fields f;
  f.num(channel).num(sequence).num(log_time).num(publish_time);
  f.raw({reinterpret_cast<const char*>(data.data()), data.size()});
  chunk_ += record(kMessage, f);
  chunk_start_ = first_in_chunk ? log_time : std::min(chunk_start_, log_time);
  chunk_end_ = first_in_chunk ? log_time : std::max(chunk_end_, log_time);
  first_time_ = message_count_ == 0 ? log_time : std::min(first_time_, log_time);
  last_time_ = message_count_ == 0 ? log_time : std::max(last_time_, log_time);
  ++message_count_;
  ++c.count;
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start = chunk_index_.empty() ? 0 : chunk_start_;
  ci.end = chunk_index_.empty() ? 0 : chunk_end_;
  ci.offset = offset_;
  ci.size = chunk_.size();
  Fields f;
  f.num(ci.start).num(ci.end).num(static_cast<std::uint64_t>(chunk_.size()));
  f.num(crc32(chunk_)).str("");  // uncompressed
  f.num(static_cast<std::uint64_t>(chunk_.size())).raw(chunk_);
  emit(record(kChunk, f));
  ci.length = offset_ - ci.offset;
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Fields e;
    for (const auto& [t, at] : entries) e.num(t).num(at);
    ci.index_offsets[channel] = offset_;
    emit(record(kMessageIndex, Fields().num(channel).str(e.bytes())));
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  for (auto& c : channels_) c.in_chunk = false;
  std::fill(schema_in_chunk_.begin(), schema_in_chunk_.end(), false);
  errno = 0;
  if (std::fflush(file_) != 0) fail("write failed");  // a complete chunk survives a crash
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flush_chunk();
  struct At {
    std::string_view name;
    std::uint64_t offset, length;
  };
  std::vector<At> metadata_at;
  for (const auto& [name, m] : metadata_) {
    const std::uint64_t at = offset_;
    emit(record(kMetadata, Fields().str(name).map(m)));
    metadata_at.push_back({name, at, offset_ - at});
  }
  emit(record(kDataEnd, Fields().num(crc_)));

  // The summary: one group per record type, each found through a Summary Offset.
  const std::uint64_t summary_start = offset_;
  crc_ = 0;  // from here: the summary CRC
  std::vector<std::pair<Op, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](Op op, const auto& write_all) {
    const std::uint64_t at = offset_;
    write_all();
    if (offset_ != at) groups.push_back({op, {at, offset_ - at}});
  };
  group(kSchema, [&] {
    for (std::size_t i = 0; i < schemas_.size(); ++i) {
      const Schema& s = schemas_[i];
      emit(schema_record(static_cast<std::uint16_t>(i + 1), s.name, s.encoding, s.data));
    }
  });
  group(kChannel, [&] {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const Channel& c = channels_[i];
      emit(channel_record(static_cast<std::uint16_t>(i), c.schema_id, c.topic, c.encoding,
                          c.metadata));
    }
  });
  group(kStatistics, [&] {
    Fields counts;
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      counts.num(static_cast<std::uint16_t>(i)).num(channels_[i].count);
    }
    Fields f;
    f.num(message_count_).num(static_cast<std::uint16_t>(schemas_.size()));
    f.num(static_cast<std::uint32_t>(channels_.size())).num(std::uint32_t{0});  // attachments
    f.num(static_cast<std::uint32_t>(metadata_.size()));
    f.num(static_cast<std::uint32_t>(chunks_.size()));
    f.num(first_time_).num(last_time_).str(counts.bytes());
    emit(record(kStatistics, f));
  });
  group(kMetadataIndex, [&] {
    for (const At& m : metadata_at) {
      emit(record(kMetadataIndex, Fields().num(m.offset).num(m.length).str(m.name)));
    }
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunks_) {
      Fields idx;
      for (const auto& [channel, at] : ci.index_offsets) idx.num(channel).num(at);
      Fields f;
      f.num(ci.start).num(ci.end).num(ci.offset).num(ci.length).str(idx.bytes());
      f.num(ci.index_length).str("").num(ci.size).num(ci.size);
      emit(record(kChunkIndex, f));
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, where] : groups) {
    emit(record(kSummaryOffset,
                Fields().num(static_cast<std::uint8_t>(op)).num(where.first).num(where.second)));
  }
  // Footer: its CRC covers the summary up to and including summary_offset_start.
  Fields head;
  head.num(static_cast<std::uint8_t>(kFooter)).num(std::uint64_t{8 + 8 + 4});
  head.num(summary_start).num(groups.empty() ? std::uint64_t{0} : summary_offset_start);
  emit(head.bytes());
  emit(Fields().num(crc_).bytes());
  emit(kMagic);
  std::FILE* f = std::exchange(file_, nullptr);
  errno = 0;
  if (std::fclose(f) != 0) fail("write failed at close");
}

}  // namespace wmr::telemetry
