#pragma once
/// @file Reading a recording (docs/TELEMETRY.md), every part of it, typed or row by row.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "wmr/telemetry/codec.hpp"

namespace wmr::telemetry {

/// One topic of a recording, summed over the parts.
struct TopicSummary {
  std::string table;  ///< "<robot>/<topic>"
  std::string robot;
  std::string topic;
  std::string type;
  std::string qos;
  std::vector<std::string> fields;
  std::uint64_t samples = 0;
  std::uint64_t seq_gaps = 0;
  std::uint64_t out_of_order = 0;
};

/// Where samples went missing: `missing` samples between `after_seq` and `next_seq`.
struct Gap {
  std::string table;
  std::uint32_t after_seq = 0;
  std::uint32_t next_seq = 0;
  std::uint64_t missing = 0;
  std::int64_t recv_ns = 0;
};

template <class T>
struct Stamped {
  std::int64_t recv_ns = 0;  ///< when the recorder got it, ns since the Unix epoch
  T msg;
};

class Recording {
 public:
  /// Opens the recording at `path` and its further parts (`stem.1.db`, ...).
  /// @throws RecordingError naming the file: missing, not SQLite, truncated, or not a wmr
  /// recording (no metadata, or a `format` other than wmr-recording/1).
  static Recording open(const std::filesystem::path& path);

  Recording(Recording&&) noexcept;
  Recording& operator=(Recording&&) noexcept;
  ~Recording();

  [[nodiscard]] const std::filesystem::path& path() const { return parts_.front(); }
  [[nodiscard]] const std::vector<std::filesystem::path>& parts() const { return parts_; }
  /// Metadata of the first part (`end_time` of the last one).
  [[nodiscard]] const std::map<std::string, std::string>& metadata() const { return metadata_; }
  /// @throws RecordingError when the key is missing.
  [[nodiscard]] const std::string& meta(const std::string& key) const;
  [[nodiscard]] const std::vector<TopicSummary>& topics() const { return topics_; }
  [[nodiscard]] bool has(const std::string& robot, const std::string& topic) const;
  /// @throws RecordingError naming the topic and listing the recorded ones.
  [[nodiscard]] const TopicSummary& topic(const std::string& robot, const std::string& topic) const;
  [[nodiscard]] std::vector<Gap> gaps() const;
  /// The topics named by `tables` ("robot/topic", or a bare topic: that topic of every robot),
  /// in that order; empty: every topic. @throws RecordingError for an unknown one.
  [[nodiscard]] std::vector<const TopicSummary*> select(
      const std::vector<std::string>& tables) const;

  /// Calls f(recv_ns, cells) for every row of `table` (every part, in order). Cells are in the
  /// order of the summary's `fields`.
  void for_each_row(const std::string& table,
                    const std::function<void(std::int64_t, const std::vector<Value>&)>& f) const;

  /// Every sample of `robot/topic` as messages of type T.
  /// @throws RecordingError when the topic is missing, of another type, or a row does not decode.
  template <bus::Message T>
  std::vector<Stamped<T>> read(const std::string& robot, const std::string& topic_name) const {
    const TopicSummary& s = topic(robot, topic_name);
    if (s.type != T::kTypeName) {
      throw RecordingError(path().string() + ": " + s.table + " holds " + s.type + ", not " +
                           std::string(T::kTypeName));
    }
    std::vector<Stamped<T>> out;
    // `samples` is the file's word (a crafted one may say 2^63: fuzz_recording found
    // vector::reserve throwing length_error): a hint, bounded, never trusted as a size.
    out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(s.samples, 1u << 16)));
    std::uint64_t row = 0;
    for_each_row(s.table, [&](std::int64_t recv_ns, const std::vector<Value>& cells) {
      ++row;
      try {
        out.push_back({recv_ns, decode<T>(cells)});
      } catch (const RecordingError& e) {
        throw RecordingError(path().string() + ": " + s.table + " row " + std::to_string(row) +
                             ": " + e.what());
      }
    });
    return out;
  }

 private:
  Recording() = default;
  std::vector<std::filesystem::path> parts_;
  std::map<std::string, std::string> metadata_;
  std::vector<TopicSummary> topics_;
};

/// The message kind of a recorded topic (its `type`, e.g. "wmr::msg::Pose").
/// @throws RecordingError naming the table when the type is none of this wmr's.
bus::MessageKind kind_of(const TopicSummary& topic);

/// Writes one CSV file per table into `dir/<robot>/<topic>.csv` (header `recv_ns` + the fields;
/// numbers in the shortest exact form) and `dir/metadata.csv`. `tables` empty: all of them.
/// Returns the files written. @throws RecordingError for an unknown table.
std::vector<std::filesystem::path> export_csv(const Recording& rec,
                                              const std::filesystem::path& dir,
                                              const std::vector<std::string>& tables = {});

/// What export_mcap wrote.
struct McapExport {
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::size_t channels = 0;
};

/// Writes the recording (`tables` as for select()) as MCAP (docs/TELEMETRY.md, "MCAP"): one
/// channel per robot topic, named like the DDS topic ("mario/pose"), its schema the topic type's
/// IDL (`omgidl`), each message the CDR bytes DDS sends (`cdr`), log time and publish time the
/// recorder's reception time, sequence the message's `seq` where it has one; the recording's
/// metadata as a Metadata record `wmr-recording`. Messages are written in log-time order.
/// @throws RecordingError for an unknown table or type, McapError when writing fails (an
/// existing `out` is refused unless `overwrite`).
McapExport export_mcap(const Recording& rec, const std::filesystem::path& out,
                       const std::vector<std::string>& tables = {}, bool overwrite = false);

}  // namespace wmr::telemetry
