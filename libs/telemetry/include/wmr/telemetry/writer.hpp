#pragma once
/// @file Writing a recording (docs/TELEMETRY.md): one SQLite file in WAL mode, one table per
/// topic, a metadata table, per-topic sequence-gap counting, commits every `commit_period_s`
/// from a background thread, at a fixed rate (a SIGKILL loses at most the samples of the last
/// commit period), and splitting into parts by size or duration (bounded file size for long
/// recordings).
///
/// The commit thread never throws (docs/RELIABILITY.md): a commit that fails (disk full, an I/O
/// error, a file locked by another process) is rolled back, kept, and tried again with the next
/// one; health() says what failed, naming the file. Meanwhile samples are held in memory, at most
/// `max_pending`; past that new ones are dropped and counted. A split whose next part cannot be
/// created (it exists, or the disk is full) is given up: the recording goes on in the current part.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "wmr/telemetry/codec.hpp"

namespace wmr::telemetry {

/// One recorded topic.
struct TopicSpec {
  std::string robot;  ///< e.g. "mario"
  std::string topic;  ///< suffix, e.g. "pose"
  std::string type;   ///< IDL type name
  std::string qos;    ///< the reader's QoS profile
  std::vector<Column> columns;
  bool has_seq = false;  ///< a `seq` column: counted for gaps
  [[nodiscard]] std::string table() const { return robot + "/" + topic; }
};

/// The spec of topic `robot/topic` of message type T.
template <bus::Message T>
TopicSpec topic_spec(std::string robot, std::string topic, std::string qos) {
  return {std::move(robot), std::move(topic), std::string(T::kTypeName), std::move(qos),
          columns<T>(), requires(const T& m){m.seq;
}
};  // namespace wmr::telemetry
}

struct WriterOptions {
  double commit_period_s = 0.2;   ///< a transaction per period (what a crash can lose)
  std::uint64_t split_bytes = 0;  ///< start a new part past this size (0: never)
  double split_s = 0.0;           ///< start a new part after this long (0: never)
  /// `synchronous=FULL`: a committed sample survives a power cut, not only a crash of the process
  /// (its cost: docs/PERFORMANCE.md).
  bool durable = false;
  /// Samples held in memory while commits fail; past it new samples are dropped and counted.
  std::size_t max_pending = 1'000'000;
  /// An existing recording at the path is continued, not refused: a new part is linked after its
  /// last one (a recorder started again after it died, docs/RELIABILITY.md). Only the same run's:
  /// its metadata `run_id` equals `run_id` (given), or else it did not end cleanly.
  bool continue_existing = false;
  std::string run_id;  ///< this run's id (the launcher's WMR_RUN_ID), written as `run_id`
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Counters of one topic, over every part so far.
struct TopicCounters {
  std::uint64_t samples = 0;       ///< appended (received)
  std::uint64_t committed = 0;     ///< of those, in the file (the rest is held, or was lost)
  std::uint64_t seq_gaps = 0;      ///< samples missing between received seq numbers
  std::uint64_t out_of_order = 0;  ///< samples whose seq was not above the newest
  std::uint64_t dropped = 0;       ///< not recorded: `max_pending` were held while commits failed
};

/// What went wrong while writing, if anything (RecordingWriter::health()).
struct WriterHealth {
  std::string error;          ///< the newest error, naming the file; empty: none so far
  std::uint64_t errors = 0;   ///< failed commits and splits
  bool failing = false;       ///< the newest commit failed (its samples are held for the next)
  std::uint64_t dropped = 0;  ///< samples dropped, every topic
  std::size_t held = 0;       ///< samples held in memory now (not yet committed)
  std::uint64_t commits = 0;  ///< transactions committed
  double commit_s_sum = 0.0;  ///< their total duration (BEGIN to COMMIT, fsync included)
  double commit_s_max = 0.0;  ///< the longest
};

/// The path of part `index` of a recording at `path` (part 0 is `path` itself; then
/// `stem.1.db`, `stem.2.db`, ...).
std::filesystem::path part_path(const std::filesystem::path& path, std::size_t index);

/// Nanoseconds since the Unix epoch (what `recv_ns` holds).
std::int64_t now_ns();

class RecordingWriter {
 public:
  /// Creates `path` (an existing file there is refused: nothing is overwritten, unless
  /// `continue_existing`: then a new part follows its last part) with `metadata`.
  /// @throws RecordingError when it exists or cannot be written; std::invalid_argument for bad
  /// options.
  RecordingWriter(std::filesystem::path path, std::map<std::string, std::string> metadata,
                  WriterOptions options = {});
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Adds a topic (its table is created at once). Returns its id for append().
  std::size_t add_topic(const TopicSpec& spec);

  /// Queues one sample (thread-safe; never blocks on the disk). `row` is in the order of the
  /// spec's columns; `seq` is counted for gaps when the topic has one.
  void append(std::size_t topic, std::int64_t recv_ns, std::vector<Value> row,
              std::optional<std::uint32_t> seq = std::nullopt);

  template <bus::Message T>
  void append_message(std::size_t topic, std::int64_t recv_ns, const T& m) {
    std::optional<std::uint32_t> seq;
    if constexpr (requires { m.seq; }) seq = m.seq;
    append(topic, recv_ns, encode(m), seq);
  }

  /// Sets (or replaces) a metadata entry; written with the next commit.
  void set_metadata(const std::string& key, const std::string& value);

  /// Commits everything queued now. @throws RecordingError when the commit fails (what was
  /// queued is kept for the next one).
  void flush();

  /// Flushes, writes `end_time`, `commits` (count, mean and max duration: what --durable costs)
  /// and `dropped_samples` when some were dropped, checkpoints the
  /// WAL into the file and closes it. Idempotent. @throws RecordingError when the last commit
  /// failed: the file is closed anyway and holds everything committed before.
  void close();

  [[nodiscard]] WriterHealth health() const;

  [[nodiscard]] TopicCounters counters(std::size_t topic) const;
  [[nodiscard]] const TopicSpec& spec(std::size_t topic) const;
  [[nodiscard]] std::size_t topic_count() const;
  [[nodiscard]] std::vector<std::filesystem::path> parts() const;
  /// Samples queued and not yet committed (bounded by what arrives in one commit period).
  [[nodiscard]] std::size_t pending() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmr::telemetry
