#include "wmr/telemetry/writer.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "sqlite.hpp"

namespace wmr::telemetry {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

void WriterOptions::validate() const {
  if (!(std::isfinite(commit_period_s) && commit_period_s > 0.0 && commit_period_s <= 1.0)) {
    throw std::invalid_argument("commit period " + std::to_string(commit_period_s) +
                                " s: expected 0 < period ≤ 1 s (a crash loses at most one)");
  }
  if (!(std::isfinite(split_s) && split_s >= 0.0)) {
    throw std::invalid_argument("split after " + std::to_string(split_s) +
                                " s: expected ≥ 0 (0: never)");
  }
  if (split_bytes != 0 && split_bytes < 64 * 1024) {
    throw std::invalid_argument("split size " + std::to_string(split_bytes) +
                                " bytes: expected 0 (never) or ≥ 64 KiB");
  }
}

fs::path part_path(const fs::path& path, std::size_t index) {
  if (index == 0) return path;
  fs::path p = path;
  const std::string ext = path.extension().string();
  p.replace_filename(path.stem().string() + "." + std::to_string(index) + ext);
  return p;
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string sql_type(ColumnType t) {
  switch (t) {
    case ColumnType::kInteger:
      return "INTEGER";
    case ColumnType::kReal:
      return "REAL";
    case ColumnType::kText:
      return "TEXT";
  }
  return "TEXT";
}

struct Pending {
  std::size_t topic;
  std::int64_t recv_ns;
  std::vector<Value> row;
};

struct PendingGap {
  std::size_t topic;
  std::uint32_t after_seq;
  std::uint32_t next_seq;
  std::int64_t recv_ns;
};

struct TopicState {
  TopicSpec spec;
  TopicCounters total;
  TopicCounters in_part;  ///< committed into the current part
  std::optional<std::uint32_t> last_seq;
};

}  // namespace

struct RecordingWriter::Impl {
  fs::path path;
  WriterOptions options;

  mutable std::mutex mutex;  // queue, counters, metadata
  std::vector<Pending> queue;
  std::vector<PendingGap> gap_queue;
  std::vector<TopicState> topics;
  std::vector<std::size_t> new_topics;
  std::map<std::string, std::string> metadata;
  bool metadata_dirty = true;

  std::mutex db_mutex;  // the database (the thread, flush(), close())
  sql::Db db;
  std::vector<std::unique_ptr<sql::Stmt>> inserts;
  std::size_t part = 0;
  SteadyClock::time_point part_start = SteadyClock::now();
  std::vector<fs::path> parts;
  bool closed = false;

  std::condition_variable wake;
  bool stop = false;
  std::thread thread;

  void open_part() {
    const fs::path p = part_path(path, part);
    if (fs::exists(p) || fs::exists(p.string() + "-wal")) {
      throw RecordingError(p.string() +
                           " already exists: choose another name (a recording is "
                           "never overwritten)");
    }
    if (!p.parent_path().empty()) fs::create_directories(p.parent_path());
    db = sql::Db(p, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    db.exec("PRAGMA journal_mode=WAL");
    db.exec("PRAGMA synchronous=NORMAL");
    db.exec(
        "CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE topics(table_name TEXT PRIMARY KEY, robot TEXT, topic TEXT, type TEXT, "
        "qos TEXT, fields TEXT, samples INTEGER, seq_gaps INTEGER, out_of_order INTEGER);"
        "CREATE TABLE gaps(table_name TEXT, after_seq INTEGER, next_seq INTEGER, "
        "missing INTEGER, recv_ns INTEGER);");
    parts.push_back(p);
    part_start = SteadyClock::now();
    inserts.clear();
    std::lock_guard lock(mutex);
    metadata["part"] = std::to_string(part);
    metadata_dirty = true;
    new_topics.clear();
    for (std::size_t i = 0; i < topics.size(); ++i) {
      topics[i].in_part = {};
      new_topics.push_back(i);
    }
  }

  void create_table(std::size_t index, const TopicSpec& s) {
    std::string sql = "CREATE TABLE " + sql::quote(s.table()) + "(recv_ns INTEGER NOT NULL";
    std::string insert = "INSERT INTO " + sql::quote(s.table()) + " VALUES (?";
    for (const auto& c : s.columns) {
      sql += ", " + sql::quote(c.name) + " " + sql_type(c.type);
      insert += ",?";
    }
    db.exec(sql + ")");
    if (inserts.size() <= index) inserts.resize(index + 1);
    inserts[index] = std::make_unique<sql::Stmt>(db, insert + ")");
  }

  void write_topic_row(const TopicState& t) {
    sql::Stmt st(db, "INSERT OR REPLACE INTO topics VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    nlohmann::json fields = nlohmann::json::array();
    for (const auto& c : t.spec.columns) fields.push_back(c.name);
    st.bind(1, t.spec.table());
    st.bind(2, t.spec.robot);
    st.bind(3, t.spec.topic);
    st.bind(4, t.spec.type);
    st.bind(5, t.spec.qos);
    st.bind(6, fields.dump());
    st.bind(7, static_cast<std::int64_t>(t.in_part.samples));
    st.bind(8, static_cast<std::int64_t>(t.in_part.seq_gaps));
    st.bind(9, static_cast<std::int64_t>(t.in_part.out_of_order));
    st.step();
  }

  struct Batch {
    std::vector<Pending> rows;
    std::vector<PendingGap> gaps;
    std::vector<std::size_t> created;
    std::map<std::string, std::string> meta;
    bool meta_dirty = false;
    [[nodiscard]] bool empty() const {
      return rows.empty() && gaps.empty() && created.empty() && !meta_dirty;
    }
  };

  Batch take() {
    Batch b;
    std::lock_guard lock(mutex);
    b.rows.swap(queue);
    b.gaps.swap(gap_queue);
    b.created.swap(new_topics);
    if (metadata_dirty) b.meta = metadata;
    b.meta_dirty = std::exchange(metadata_dirty, false);
    return b;
  }

  /// One transaction with everything queued; first a new part when this one is full. Caller
  /// holds db_mutex.
  void commit(bool may_split = true) {
    Batch b = take();
    if (b.empty()) return;
    if (may_split && !b.rows.empty() && part_is_full()) {
      finish_part();
      ++part;
      open_part();
      Batch fresh = take();  // every table and the metadata again, and what came meanwhile
      b.rows.insert(b.rows.end(), std::make_move_iterator(fresh.rows.begin()),
                    std::make_move_iterator(fresh.rows.end()));
      b.gaps.insert(b.gaps.end(), fresh.gaps.begin(), fresh.gaps.end());
      b.created = std::move(fresh.created);
      b.meta = std::move(fresh.meta);
      b.meta_dirty = true;
    }
    write(b);
  }

  void write(const Batch& b) {
    db.exec("BEGIN");
    std::vector<TopicCounters> added;
    {
      std::lock_guard lock(mutex);
      for (std::size_t i : b.created) create_table(i, topics[i].spec);
      added.resize(topics.size());  // add_topic() may grow `topics` once the lock is released
    }
    for (const auto& r : b.rows) {
      sql::Stmt& st = *inserts.at(r.topic);
      st.bind(1, r.recv_ns);
      for (std::size_t c = 0; c < r.row.size(); ++c) {
        st.bind_value(static_cast<int>(c + 2), r.row[c]);
      }
      st.step();
      st.reset();
      ++added[r.topic].samples;
    }
    if (!b.gaps.empty()) {
      sql::Stmt st(db, "INSERT INTO gaps VALUES (?, ?, ?, ?, ?)");
      for (const auto& g : b.gaps) {
        std::string table;
        {
          std::lock_guard lock(mutex);
          table = topics[g.topic].spec.table();
        }
        st.bind(1, table);
        st.bind(2, std::int64_t{g.after_seq});
        st.bind(3, std::int64_t{g.next_seq});
        st.bind(4, std::int64_t{g.next_seq} - g.after_seq - 1);
        st.bind(5, g.recv_ns);
        st.step();
        st.reset();
        added[g.topic].seq_gaps += g.next_seq - g.after_seq - 1;
      }
    }
    // Only the topics this batch knew (`added`): one registered since has no table in this
    // transaction yet; the next batch creates it and writes its topic row.
    std::vector<TopicState> snapshot;
    {
      std::lock_guard lock(mutex);
      for (std::size_t i = 0; i < added.size(); ++i) {
        topics[i].in_part.samples += added[i].samples;
        topics[i].in_part.seq_gaps += added[i].seq_gaps;
      }
      snapshot.assign(topics.begin(), topics.begin() + static_cast<std::ptrdiff_t>(added.size()));
    }
    for (std::size_t i = 0; i < snapshot.size(); ++i) {
      if (added[i].samples != 0 || added[i].seq_gaps != 0 ||
          std::find(b.created.begin(), b.created.end(), i) != b.created.end()) {
        write_topic_row(snapshot[i]);
      }
    }
    if (b.meta_dirty) {
      sql::Stmt st(db, "INSERT OR REPLACE INTO metadata VALUES (?, ?)");
      for (const auto& [k, v] : b.meta) {
        st.bind(1, k);
        st.bind(2, v);
        st.step();
        st.reset();
      }
    }
    db.exec("COMMIT");
  }

  [[nodiscard]] bool part_is_full() const {
    if (options.split_s > 0.0 &&
        SteadyClock::now() - part_start >= std::chrono::duration<double>(options.split_s)) {
      return true;
    }
    if (options.split_bytes > 0) {
      std::error_code ec;
      const auto main = fs::file_size(parts.back(), ec);
      const std::uintmax_t main_bytes = ec ? 0 : main;
      const auto wal = fs::file_size(parts.back().string() + "-wal", ec);
      const std::uintmax_t wal_bytes = ec ? 0 : wal;
      if (main_bytes + wal_bytes >= options.split_bytes) return true;
    }
    return false;
  }

  /// end_time, then the WAL into the file, and closed. Caller holds db_mutex.
  void finish_part() {
    Batch b;
    {
      std::lock_guard lock(mutex);
      metadata["end_time"] = utc_now();
      b.meta = metadata;
      b.meta_dirty = true;
      metadata["end_time"] = "";
    }
    write(b);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    inserts.clear();  // statements first: a connection with live statements does not close
    db = sql::Db();
  }

  void run() {
    std::unique_lock lock(mutex);
    while (!stop) {
      wake.wait_for(lock, std::chrono::duration<double>(options.commit_period_s));
      if (stop) break;
      lock.unlock();
      {
        std::lock_guard db_lock(db_mutex);
        if (!closed) commit();
      }
      lock.lock();
    }
  }
};

RecordingWriter::RecordingWriter(fs::path path, std::map<std::string, std::string> metadata,
                                 WriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->path = std::move(path);
  impl_->options = options;
  impl_->metadata = std::move(metadata);
  impl_->metadata["format"] = "wmr-recording/1";
  if (impl_->metadata.count("start_time") == 0) impl_->metadata["start_time"] = utc_now();
  impl_->metadata["end_time"] = "";
  {
    std::lock_guard db_lock(impl_->db_mutex);
    impl_->open_part();
    impl_->commit();
  }
  impl_->thread = std::thread([this] { impl_->run(); });
}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw; close() reports
  }
}

std::size_t RecordingWriter::add_topic(const TopicSpec& spec) {
  std::lock_guard lock(impl_->mutex);
  for (const auto& t : impl_->topics) {
    if (t.spec.table() == spec.table())
      throw std::invalid_argument("topic " + spec.table() + " is recorded twice");
  }
  impl_->topics.push_back({spec, {}, {}, std::nullopt});
  impl_->new_topics.push_back(impl_->topics.size() - 1);
  return impl_->topics.size() - 1;
}

void RecordingWriter::append(std::size_t topic, std::int64_t recv_ns, std::vector<Value> row,
                             std::optional<std::uint32_t> seq) {
  std::lock_guard lock(impl_->mutex);
  TopicState& t = impl_->topics.at(topic);
  if (row.size() != t.spec.columns.size()) {
    throw std::invalid_argument(t.spec.table() + ": a row of " + std::to_string(row.size()) +
                                " cells, expected " + std::to_string(t.spec.columns.size()));
  }
  ++t.total.samples;
  if (seq && t.spec.has_seq) {
    if (t.last_seq && *seq > *t.last_seq + 1) {
      t.total.seq_gaps += *seq - *t.last_seq - 1;
      impl_->gap_queue.push_back({topic, *t.last_seq, *seq, recv_ns});
    }
    if (t.last_seq && *seq <= *t.last_seq) {
      ++t.total.out_of_order;
      ++t.in_part.out_of_order;
    }
    if (!t.last_seq || *seq > *t.last_seq) t.last_seq = seq;
  }
  impl_->queue.push_back({topic, recv_ns, std::move(row)});
}

void RecordingWriter::set_metadata(const std::string& key, const std::string& value) {
  std::lock_guard lock(impl_->mutex);
  impl_->metadata[key] = value;
  impl_->metadata_dirty = true;
}

void RecordingWriter::flush() {
  std::lock_guard db_lock(impl_->db_mutex);
  if (impl_->closed) throw RecordingError(impl_->path.string() + ": flush after close");
  impl_->commit();
}

void RecordingWriter::close() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stop = true;
  }
  impl_->wake.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
  std::lock_guard db_lock(impl_->db_mutex);
  if (impl_->closed) return;
  impl_->closed = true;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->metadata["end_time"] = utc_now();
    impl_->metadata_dirty = true;
  }
  impl_->commit(/*may_split=*/false);
  impl_->db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  impl_->inserts.clear();
  impl_->db = sql::Db();
}

TopicCounters RecordingWriter::counters(std::size_t topic) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->topics.at(topic).total;
}

const TopicSpec& RecordingWriter::spec(std::size_t topic) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->topics.at(topic).spec;
}

std::size_t RecordingWriter::topic_count() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->topics.size();
}

std::vector<fs::path> RecordingWriter::parts() const {
  std::lock_guard lock(impl_->db_mutex);
  return impl_->parts;
}

std::size_t RecordingWriter::pending() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->queue.size();
}

}  // namespace wmr::telemetry
