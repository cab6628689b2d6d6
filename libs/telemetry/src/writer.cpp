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

  mutable std::mutex mutex;  // queue, counters, metadata, health
  std::vector<Pending> queue;
  std::vector<PendingGap> gap_queue;
  std::vector<TopicState> topics;
  std::vector<std::size_t> new_topics;
  std::map<std::string, std::string> metadata;
  bool metadata_dirty = true;
  WriterHealth health;
  std::size_t held = 0;  ///< rows of `retry` (under `mutex`: append() bounds the queue with it)

  std::mutex db_mutex;  // the database (the thread, flush(), close())
  sql::Db db;
  std::vector<std::unique_ptr<sql::Stmt>> inserts;
  std::size_t part = 0;
  SteadyClock::time_point part_start = SteadyClock::now();
  std::vector<fs::path> parts;
  bool closed = false;
  bool split_given_up = false;

  std::condition_variable wake;
  bool stop = false;
  std::thread thread;

  /// A new part file: the schema and its first metadata (format, part = `index`, next_part = "")
  /// in one transaction, so that a part is never without them, even if a kill follows at once.
  [[nodiscard]] sql::Db create_part(const fs::path& p, std::size_t index) const {
    if (fs::exists(p) || fs::exists(p.string() + "-wal")) {
      throw RecordingError(p.string() +
                           " already exists: choose another name (a recording is "
                           "never overwritten)");
    }
    std::error_code ec;
    if (!p.parent_path().empty()) fs::create_directories(p.parent_path(), ec);
    if (ec) throw RecordingError(p.parent_path().string() + ": cannot create: " + ec.message());
    try {
      sql::Db d(p, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
      // A file locked by another process: fail this commit soon (it is tried again with the
      // next), rather than hold the database for seconds.
      d.busy_timeout(std::chrono::milliseconds(100));
      d.exec("PRAGMA journal_mode=WAL");
      d.exec(options.durable ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
      d.exec(
          "BEGIN;"
          "CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT);"
          "CREATE TABLE topics(table_name TEXT PRIMARY KEY, robot TEXT, topic TEXT, type TEXT, "
          "qos TEXT, fields TEXT, samples INTEGER, seq_gaps INTEGER, out_of_order INTEGER);"
          "CREATE TABLE gaps(table_name TEXT, after_seq INTEGER, next_seq INTEGER, "
          "missing INTEGER, recv_ns INTEGER);"
          "INSERT INTO metadata VALUES ('format', 'wmr-recording/1'), ('next_part', ''), "
          "('part', '" +
          std::to_string(index) +
          "');"
          "COMMIT;");
      return d;
    } catch (...) {  // a half-made part of ours (not someone's file: that was refused above)
      remove_part_files(p);
      throw;
    }
  }

  /// A part of ours that is not used after all: the file, its WAL and its index.
  static void remove_part_files(const fs::path& p) noexcept {
    std::error_code gone;
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(p.string() + suffix, gone);
  }

  /// `path` exists (a recorder started again): its chain of parts is followed to the last one,
  /// which gets `next_part` = a new part, made the current one.
  /// (Not through Recording::open: that runs quick_check on every part, a read of the whole
  /// recording, where this needs only each part's metadata.)
  void continue_after_last_part() {
    std::vector<fs::path> chain{path};
    for (;;) {
      sql::Db d(chain.back(), SQLITE_OPEN_READWRITE);
      std::string next;
      bool has_key = false;
      {
        sql::Stmt st(d, "SELECT value FROM metadata WHERE key = 'next_part'");
        if (st.step()) {
          has_key = true;
          next = st.text(0);
        }
      }
      fs::path candidate =
          has_key ? chain.back().parent_path() / next : part_path(path, chain.size());
      if ((has_key && next.empty()) || (!has_key && !fs::exists(candidate))) {
        // The last part. Only this run's recording is continued (the same run_id; without
        // one, a part that did not end cleanly): another run's is never appended to.
        std::string theirs;
        {
          sql::Db first(chain.front(), SQLITE_OPEN_READONLY);
          sql::Stmt id(first, "SELECT value FROM metadata WHERE key = 'run_id'");
          if (id.step()) theirs = id.text(0);
        }
        if (!options.run_id.empty() || !theirs.empty()) {
          if (theirs != options.run_id) {
            throw RecordingError(path.string() + " is the recording of run '" + theirs +
                                 "', not of this run '" + options.run_id +
                                 "': not continued (choose another --out)");
          }
        } else {
          sql::Stmt end(d, "SELECT value FROM metadata WHERE key = 'end_time'");
          if (end.step() && !end.text(0).empty()) {
            throw RecordingError(chain.back().string() + " ended cleanly at " + end.text(0) +
                                 ": it is another run's recording, not continued (choose "
                                 "another --out)");
          }
        }
        // It names the new one: the next free name (a stray file is skipped, never touched).
        std::size_t index = chain.size();
        while (fs::exists(part_path(path, index)) ||
               fs::exists(part_path(path, index).string() + "-wal"))
          ++index;
        const fs::path fresh = part_path(path, index);
        sql::Db nd = create_part(fresh, chain.size());
        sql::Stmt link(d, "INSERT OR REPLACE INTO metadata VALUES ('next_part', ?)");
        link.bind(1, fresh.filename().string());
        link.step();
        part = chain.size();
        parts = chain;
        switch_to(std::move(nd), fresh);
        return;
      }
      if (std::find(chain.begin(), chain.end(), candidate) != chain.end() ||
          fs::path(next).filename() != fs::path(next) || !fs::exists(candidate)) {
        throw RecordingError(chain.back().string() + ": next part '" + candidate.string() +
                             "' is missing or loops: cannot continue this recording (choose "
                             "another --out)");
      }
      chain.push_back(candidate);
    }
  }

  /// Makes `d` (a new part at `p`) the current one: every table and the metadata go into it with
  /// the next batch.
  void switch_to(sql::Db d, const fs::path& p) {
    inserts.clear();  // statements first: a connection with live statements does not close
    db = std::move(d);
    parts.push_back(p);
    part_start = SteadyClock::now();
    std::lock_guard lock(mutex);
    metadata["part"] = std::to_string(part);
    metadata["next_part"] = "";  // the last part, until a split names the next one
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

  void write_topic_row(const TopicSpec& spec, const TopicCounters& c) {
    sql::Stmt st(db, "INSERT OR REPLACE INTO topics VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    nlohmann::json fields = nlohmann::json::array();
    for (const auto& col : spec.columns) fields.push_back(col.name);
    st.bind(1, spec.table());
    st.bind(2, spec.robot);
    st.bind(3, spec.topic);
    st.bind(4, spec.type);
    st.bind(5, spec.qos);
    st.bind(6, fields.dump());
    st.bind(7, static_cast<std::int64_t>(c.samples));
    st.bind(8, static_cast<std::int64_t>(c.seq_gaps));
    st.bind(9, static_cast<std::int64_t>(c.out_of_order));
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
    /// `later` after this one (its metadata is the newer).
    void append(Batch&& later) {
      rows.insert(rows.end(), std::make_move_iterator(later.rows.begin()),
                  std::make_move_iterator(later.rows.end()));
      gaps.insert(gaps.end(), later.gaps.begin(), later.gaps.end());
      for (std::size_t i : later.created) {
        if (std::find(created.begin(), created.end(), i) == created.end()) created.push_back(i);
      }
      if (later.meta_dirty) meta = std::move(later.meta);
      meta_dirty = meta_dirty || later.meta_dirty;
    }
  };
  Batch retry;  ///< a batch whose commit failed: the head of the next one (db_mutex)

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

  void note_error(const std::string& what) {
    std::lock_guard lock(mutex);
    health.error = what;
    ++health.errors;
  }

  /// One transaction with the failed batch (if any) and everything queued; first a new part when
  /// this one is full. Never throws: returns the error (empty: committed). Caller holds db_mutex.
  std::string commit(bool may_split = true) {
    Batch b = std::move(retry);
    retry = {};
    b.append(take());
    if (b.empty()) return {};
    {
      std::lock_guard lock(mutex);
      held = b.rows.size();  // in memory until committed: append() bounds the queue with it
    }
    if (may_split && !b.rows.empty() && !split_given_up && part_is_full()) split(b);
    const auto t0 = SteadyClock::now();
    try {
      write(b);
    } catch (const std::exception& e) {
      abandon_transaction();
      const std::string what = std::string(e.what()) + " (" + std::to_string(b.rows.size()) +
                               " samples held, tried again every " +
                               nlohmann::json(options.commit_period_s).dump() + " s)";
      retry = std::move(b);  // `held` counts it already
      {
        std::lock_guard lock(mutex);
        health.failing = true;
      }
      note_error(what);
      return what;
    }
    const double took = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    std::lock_guard lock(mutex);
    held = 0;
    health.failing = false;
    ++health.commits;
    health.commit_s_sum += took;
    health.commit_s_max = std::max(health.commit_s_max, took);
    return {};
  }

  /// After a failed write: the transaction rolled back, every statement reset for the next try.
  void abandon_transaction() noexcept {
    for (auto& st : inserts) {
      if (st) st->reset();
    }
    if (db.get() != nullptr && sqlite3_get_autocommit(db.get()) == 0) {
      sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    }
  }

  /// Starts the next part, the new file created before the old one is finished: when it cannot
  /// be created, splitting is given up and the recording goes on in the current part.
  void split(Batch& b) {
    const fs::path next = part_path(path, part + 1);
    sql::Db d;
    try {
      d = create_part(next, part + 1);
    } catch (const std::exception& e) {
      split_given_up = true;
      note_error(std::string(e.what()) + ": no more parts, the recording goes on in " +
                 parts.back().string());
      return;
    }
    {
      std::lock_guard lock(mutex);
      metadata["next_part"] = next.filename().string();  // finish_part() writes it
    }
    try {
      finish_part();
    } catch (const std::exception& e) {
      // Not linked (the transaction with next_part failed): the new part is dropped, splitting
      // is given up, the recording goes on here.
      abandon_transaction();
      d = sql::Db();
      remove_part_files(next);
      {
        std::lock_guard lock(mutex);
        metadata["next_part"] = "";
        metadata_dirty = true;
      }
      split_given_up = true;
      note_error(std::string(e.what()) + " (linking " + next.string() + " after " +
                 parts.back().string() + "): no more parts, the recording goes on in " +
                 parts.back().string());
      return;
    }
    ++part;
    switch_to(std::move(d), next);
    b.created.clear();  // those tables are in the old part: the new one gets every table
    b.append(take());   // every table and the metadata again, and what came meanwhile
  }

  void write(const Batch& b) {
    db.exec("BEGIN");
    std::vector<TopicCounters> added;
    std::vector<std::pair<std::size_t, TopicSpec>> creating;
    {
      std::lock_guard lock(mutex);
      for (std::size_t i : b.created) creating.emplace_back(i, topics[i].spec);
      added.resize(topics.size());  // add_topic() may grow `topics` once the lock is released
    }
    // Outside the lock: a locked file makes these wait, and append() must not.
    for (const auto& [i, spec] : creating) create_table(i, spec);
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
    // transaction yet; the next batch creates it and writes its topic row. The counters count
    // once the transaction is committed.
    std::vector<std::pair<TopicSpec, TopicCounters>> rows;
    {
      std::lock_guard lock(mutex);
      for (std::size_t i = 0; i < added.size(); ++i) {
        if (added[i].samples != 0 || added[i].seq_gaps != 0 ||
            std::find(b.created.begin(), b.created.end(), i) != b.created.end()) {
          TopicCounters c = topics[i].in_part;
          c.samples += added[i].samples;
          c.seq_gaps += added[i].seq_gaps;
          rows.emplace_back(topics[i].spec, c);
        }
      }
    }
    for (const auto& [spec, c] : rows) write_topic_row(spec, c);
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
    std::lock_guard lock(mutex);
    for (std::size_t i = 0; i < added.size(); ++i) {
      topics[i].in_part.samples += added[i].samples;
      topics[i].in_part.seq_gaps += added[i].seq_gaps;
      topics[i].total.committed += added[i].samples;
    }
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

  /// end_time and next_part (throws if they are not committed), then the WAL into the file (a
  /// failure there is only noted: the part is readable with its WAL). Caller holds db_mutex.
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
    try {
      db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    } catch (const std::exception& e) {
      note_error(e.what());
    }
  }

  /// Commits every `commit_period_s` at a fixed rate (a late commit does not delay the next).
  void run() {
    const auto period = std::chrono::duration_cast<SteadyClock::duration>(
        std::chrono::duration<double>(options.commit_period_s));
    auto next = SteadyClock::now();
    std::unique_lock lock(mutex);
    while (!stop) {
      next += period;
      if (const auto now = SteadyClock::now(); next < now) next = now;
      wake.wait_until(lock, next, [this] { return stop; });
      if (stop) break;
      lock.unlock();
      {
        std::lock_guard db_lock(db_mutex);
        if (!closed) (void)commit();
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
  if (!options.run_id.empty()) impl_->metadata["run_id"] = options.run_id;
  {
    std::lock_guard db_lock(impl_->db_mutex);
    if (options.continue_existing && fs::exists(impl_->path)) {
      impl_->continue_after_last_part();
      if (auto error = impl_->commit(); !error.empty()) throw RecordingError(error);
      impl_->thread = std::thread([this] { impl_->run(); });
      return;
    }
    impl_->switch_to(impl_->create_part(impl_->path, 0), impl_->path);
    if (auto error = impl_->commit(); !error.empty()) throw RecordingError(error);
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
  if (impl_->queue.size() + impl_->held >= impl_->options.max_pending) {
    // The disk has failed for a while: this sample is not kept (its seq is not either, so the
    // next recorded one shows the gap).
    ++t.total.dropped;
    ++impl_->health.dropped;
    return;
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
  if (auto error = impl_->commit(); !error.empty()) throw RecordingError(error);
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
    const WriterHealth& h = impl_->health;
    impl_->metadata["commits"] = nlohmann::json{
        {"count", h.commits},
        {"mean_ms", h.commits != 0 ? 1e3 * h.commit_s_sum / static_cast<double>(h.commits) : 0.0},
        {"max_ms", 1e3 * h.commit_s_max},
        {"durable",
         impl_->options.durable}}.dump();
    if (impl_->health.dropped != 0) {
      impl_->metadata["dropped_samples"] = std::to_string(impl_->health.dropped);
    }
    impl_->metadata_dirty = true;
  }
  std::string error = impl_->commit(/*may_split=*/false);
  if (error.empty()) {
    try {
      impl_->db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    } catch (const std::exception& e) {  // committed, in the WAL: readable, only not merged
      error = e.what();
      impl_->note_error(error);
    }
  }
  impl_->inserts.clear();
  impl_->db = sql::Db();
  if (!error.empty()) {
    throw RecordingError(error + "; closed: " + impl_->parts.back().string() +
                         " holds what was committed before");
  }
}

WriterHealth RecordingWriter::health() const {
  std::lock_guard lock(impl_->mutex);
  WriterHealth h = impl_->health;
  h.held = impl_->queue.size() + impl_->held;
  return h;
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
