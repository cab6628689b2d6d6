#pragma once
/// @file An MCAP writer (https://mcap.dev/spec, format version 0), written from the specification:
/// the file Foxglove and PlotJuggler open (docs/TELEMETRY.md, "MCAP").
///
/// Layout: magic, Header; a data section of Chunks (uncompressed, each followed by one Message
/// Index per channel it holds; Schema and Channel records go into the chunk where they are first
/// used, so a reader that streams the file from the start can decode every chunk it reaches),
/// Metadata records, Data End (with the CRC of the data section); a summary section (Schemas,
/// Channels, Statistics with per-channel counts, Metadata Index, Chunk Indexes) with Summary
/// Offsets; Footer (summary CRC), magic. A reader seeks by time with the Chunk Indexes and by
/// channel with the Message Indexes.
///
/// If the process dies before close(), the file ends after the last complete chunk written; the
/// summary and footer are missing, which a streaming reader tolerates and an indexed one refuses.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wmr::telemetry {

/// Writing the file failed (the message names the file and the reason).
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapOptions {
  std::string profile;                  ///< Header.profile ("" = none of the well-known ones)
  std::string library = "wmr";          ///< Header.library
  std::uint64_t chunk_bytes = 1 << 20;  ///< a chunk is closed once its records reach this size
};

class McapWriter {
 public:
  /// Creates `path` (refusing an existing file unless `overwrite`) and writes magic and Header.
  /// @throws McapError naming the file.
  explicit McapWriter(const std::filesystem::path& path, McapOptions options = {},
                      bool overwrite = false);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  /// Closes the file if close() was not called (errors are then lost: call close()).
  ~McapWriter();

  /// A schema; ids count from 1.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel on `schema_id` (0 = no schema); ids count from 0.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// A Metadata record (written at close, outside the chunks).
  void add_metadata(std::string_view name, const std::map<std::string, std::string>& metadata);
  /// One message. Times are ns since the Unix epoch.
  /// @throws std::invalid_argument for an unknown channel; McapError when writing fails.
  void write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, std::span<const std::uint8_t> data);
  /// Writes the last chunk, the summary and the footer, and closes the file.
  /// @throws McapError naming the file.
  void close();

  [[nodiscard]] std::uint64_t messages() const { return message_count_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return offset_; }

 private:
  struct Schema {
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t schema_id = 0;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
    bool in_chunk = false;  ///< its record is in the open chunk
    std::uint64_t count = 0;
  };
  struct ChunkIndex {
    std::uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0, size = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };

  void flush_chunk();
  void emit(std::string_view bytes);  ///< to the file, counting the offset and the data CRC
  void fail(const std::string& what) const;

  std::filesystem::path path_;
  McapOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;  ///< running CRC-32 of what was written (the data section's CRC)

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata_;
  std::vector<bool> schema_in_chunk_;

  std::string chunk_;  ///< records of the open chunk
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;

  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

/// CRC-32 (ISO-HDLC, the zlib one) of `bytes`, continuing from `crc` (0 to start).
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

}  // namespace wmr::telemetry
