#include "wmr/telemetry/reader.hpp"

#include <charconv>
#include <fstream>
#include <tuple>

#include "sqlite.hpp"
#include "wmr/bus/topics.hpp"
#include "wmr/telemetry/writer.hpp"

namespace wmr::telemetry {

namespace fs = std::filesystem;

namespace {

sql::Db open_part(const fs::path& p) {
  if (!fs::exists(p)) throw RecordingError(p.string() + ": no such recording");
  if (!fs::is_regular_file(p)) throw RecordingError(p.string() + ": not a file");
  // Read-write so that the WAL of a recorder that was killed is read (no repair step needed).
  sql::Db db(p, SQLITE_OPEN_READWRITE);
  sql::Stmt check(db, "PRAGMA quick_check");
  while (check.step()) {
    const std::string r = check.text(0);
    if (r != "ok") throw RecordingError(p.string() + ": damaged or truncated (" + r + ")");
  }
  return db;
}

bool has_table(const sql::Db& db, const std::string& name) {
  sql::Stmt st(db, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?");
  st.bind(1, name);
  return st.step();
}

}  // namespace

Recording::Recording(Recording&&) noexcept = default;
Recording& Recording::operator=(Recording&&) noexcept = default;
Recording::~Recording() = default;

Recording Recording::open(const fs::path& path) {
  Recording r;
  fs::path p = path;
  for (std::size_t i = 0;; ++i) {
    sql::Db db = open_part(p);
    if (!has_table(db, "metadata") || !has_table(db, "topics")) {
      throw RecordingError(p.string() +
                           ": not a wmr recording (no metadata or topics table; expected a file "
                           "written by wmr-recorder)");
    }
    std::map<std::string, std::string> meta;
    {
      sql::Stmt st(db, "SELECT key, value FROM metadata");
      while (st.step()) meta[st.text(0)] = st.text(1);
    }
    if (meta["format"] != "wmr-recording/1") {
      throw RecordingError(p.string() + ": format '" + meta["format"] +
                           "', expected wmr-recording/1");
    }
    if (i == 0) {
      r.metadata_ = meta;
    } else {
      r.metadata_["end_time"] = meta["end_time"];
    }
    sql::Stmt st(db,
                 "SELECT table_name, robot, topic, type, qos, fields, samples, seq_gaps, "
                 "out_of_order FROM topics ORDER BY rowid");
    while (st.step()) {
      const std::string table = st.text(0);
      auto it = std::find_if(r.topics_.begin(), r.topics_.end(),
                             [&](const TopicSummary& s) { return s.table == table; });
      if (it == r.topics_.end()) {
        TopicSummary s;
        s.table = table;
        s.robot = st.text(1);
        s.topic = st.text(2);
        s.type = st.text(3);
        s.qos = st.text(4);
        const auto fields = nlohmann::json::parse(st.text(5), nullptr, false);
        if (!fields.is_array())
          throw RecordingError(p.string() + ": topics." + table + ".fields is not a JSON list");
        for (const auto& f : fields) s.fields.push_back(f.get<std::string>());
        r.topics_.push_back(s);
        it = std::prev(r.topics_.end());
      }
      it->samples += static_cast<std::uint64_t>(st.integer(6));
      it->seq_gaps += static_cast<std::uint64_t>(st.integer(7));
      it->out_of_order += static_cast<std::uint64_t>(st.integer(8));
    }
    r.parts_.push_back(p);
    // A part names the next one, a file beside it, when the writer split there ("": the last
    // part). Without the key (older recordings) the next part is the file with the next name.
    if (const auto next = meta.find("next_part"); next != meta.end()) {
      if (next->second.empty()) break;
      const fs::path name(next->second);
      if (name.filename() != name || name == "." || name == ".." ||
          std::find(r.parts_.begin(), r.parts_.end(), p.parent_path() / name) != r.parts_.end()) {
        throw RecordingError(p.string() + ": next part '" + next->second +
                             "': expected the name of a new file beside it");
      }
      p = p.parent_path() / name;
      if (!fs::exists(p)) {
        throw RecordingError(r.parts_.back().string() + ": its next part " + p.string() +
                             " is missing (keep a recording's parts together)");
      }
    } else {
      p = part_path(path, i + 1);
      if (!fs::exists(p)) break;
    }
  }
  return r;
}

const std::string& Recording::meta(const std::string& key) const {
  const auto it = metadata_.find(key);
  if (it == metadata_.end()) throw RecordingError(path().string() + ": no metadata '" + key + "'");
  return it->second;
}

bool Recording::has(const std::string& robot, const std::string& topic_name) const {
  return std::any_of(topics_.begin(), topics_.end(), [&](const TopicSummary& s) {
    return s.robot == robot && s.topic == topic_name;
  });
}

const TopicSummary& Recording::topic(const std::string& robot,
                                     const std::string& topic_name) const {
  for (const auto& s : topics_) {
    if (s.robot == robot && s.topic == topic_name) return s;
  }
  std::string list;
  for (const auto& s : topics_) list += (list.empty() ? "" : ", ") + s.table;
  throw RecordingError(path().string() + ": no topic " + robot + "/" + topic_name +
                       "; recorded: " + (list.empty() ? "none" : list));
}

std::vector<Gap> Recording::gaps() const {
  std::vector<Gap> out;
  for (const auto& p : parts_) {
    sql::Db db(p, SQLITE_OPEN_READWRITE);
    sql::Stmt st(db,
                 "SELECT table_name, after_seq, next_seq, missing, recv_ns FROM gaps ORDER BY "
                 "rowid");
    while (st.step()) {
      out.push_back({st.text(0), static_cast<std::uint32_t>(st.integer(1)),
                     static_cast<std::uint32_t>(st.integer(2)),
                     static_cast<std::uint64_t>(st.integer(3)), st.integer(4)});
    }
  }
  return out;
}

void Recording::for_each_row(
    const std::string& table,
    const std::function<void(std::int64_t, const std::vector<Value>&)>& f) const {
  const auto known = std::find_if(topics_.begin(), topics_.end(),
                                  [&](const TopicSummary& s) { return s.table == table; });
  if (known == topics_.end()) {
    std::string list;
    for (const auto& s : topics_) list += (list.empty() ? "" : ", ") + s.table;
    throw RecordingError(path().string() + ": no topic " + table +
                         "; recorded: " + (list.empty() ? "none" : list));
  }
  std::vector<Value> cells(known->fields.size());
  for (const auto& p : parts_) {
    sql::Db db(p, SQLITE_OPEN_READWRITE);
    if (!has_table(db, table)) continue;
    sql::Stmt st(db, "SELECT * FROM " + sql::quote(table) + " ORDER BY rowid");
    if (static_cast<std::size_t>(st.columns()) != cells.size() + 1) {
      throw RecordingError(p.string() + ": " + table + " has " + std::to_string(st.columns()) +
                           " columns, its topic row lists " + std::to_string(cells.size() + 1));
    }
    while (st.step()) {
      for (std::size_t c = 0; c < cells.size(); ++c) cells[c] = st.value(static_cast<int>(c + 1));
      f(st.integer(0), cells);
    }
  }
}

namespace {

void append_csv_cell(std::string& out, const Value& v) {
  if (const auto* n = std::get_if<std::int64_t>(&v)) {
    out += std::to_string(*n);
  } else if (const auto* d = std::get_if<double>(&v)) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, *d);
    out.append(buf, r.ptr);
  } else if (const auto* t = std::get_if<std::string>(&v)) {
    if (t->find_first_of(",\"\n\r") == std::string::npos) {
      out += *t;
    } else {
      out += '"';
      for (char c : *t) {
        if (c == '"') out += '"';
        out += c;
      }
      out += '"';
    }
  } else {
    out += "nan";  // NULL: SQLite's NaN
  }
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f << text;
  if (!f) throw RecordingError("cannot write " + p.string());
}

void check_export_names(const Recording& rec, const TopicSummary& s) {
  if (!bus::is_valid_robot_name(s.robot)) {
    throw RecordingError(rec.path().string() + ": topic " + s.table + ": robot name '" + s.robot +
                         "' is not a valid robot name (expected 1.." +
                         std::to_string(bus::kRobotNameMax) +
                         " characters [A-Za-z0-9_] starting with a letter); nothing exported");
  }
  const bool known = std::any_of(bus::kTopicTable.begin(), bus::kTopicTable.end(),
                                 [&](const bus::TopicInfo& t) { return t.suffix == s.topic; });
  if (!known) {
    std::string list;
    for (const auto& t : bus::kTopicTable)
      list += (list.empty() ? "" : ", ") + std::string(t.suffix);
    throw RecordingError(rec.path().string() + ": topic " + s.table + ": topic name '" + s.topic +
                         "' is not a known topic (expected one of " + list + "); nothing exported");
  }
}

}  // namespace

std::vector<const TopicSummary*> Recording::select(const std::vector<std::string>& tables) const {
  std::vector<const TopicSummary*> chosen;
  if (tables.empty()) {
    for (const auto& s : topics_) chosen.push_back(&s);
    return chosen;
  }
  for (const auto& t : tables) {
    const auto slash = t.find('/');
    if (slash == std::string::npos) {
      bool any = false;  // a bare topic name: that topic of every robot
      for (const auto& s : topics_) {
        if (s.topic == t) {
          chosen.push_back(&s);
          any = true;
        }
      }
      if (!any) (void)topic(topics_.empty() ? "" : topics_.front().robot, t);
    } else {
      chosen.push_back(&topic(t.substr(0, slash), t.substr(slash + 1)));
    }
  }
  return chosen;
}

bus::MessageKind kind_of(const TopicSummary& topic) {
  for (std::uint32_t k = 0; k < std::tuple_size_v<bus::AllMessages>; ++k) {
    const auto kind = static_cast<bus::MessageKind>(k);
    if (bus::type_name(kind) == topic.type) return kind;
  }
  throw RecordingError(topic.table + ": type '" + topic.type + "' is not a wmr topic type");
}

std::vector<fs::path> export_csv(const Recording& rec, const fs::path& dir,
                                 const std::vector<std::string>& tables) {
  const std::vector<const TopicSummary*> chosen = rec.select(tables);
  // Robot and topic names come from the file: data, never paths. Every one is checked before
  // anything is written (a crafted recording must not write outside `dir`).
  for (const TopicSummary* s : chosen) check_export_names(rec, *s);
  std::vector<fs::path> written;
  for (const TopicSummary* s : chosen) {
    std::string text = "recv_ns";
    for (const auto& f : s->fields) {
      text += ',';
      append_csv_cell(text, Value{f});
    }
    text += '\n';
    rec.for_each_row(s->table, [&](std::int64_t recv_ns, const std::vector<Value>& cells) {
      text += std::to_string(recv_ns);
      for (const auto& c : cells) {
        text += ',';
        append_csv_cell(text, c);
      }
      text += '\n';
    });
    const fs::path p = dir / s->robot / (s->topic + ".csv");
    write_file(p, text);
    written.push_back(p);
  }
  std::string meta = "key,value\n";
  for (const auto& [k, v] : rec.metadata()) {
    append_csv_cell(meta, Value{k});
    meta += ',';
    append_csv_cell(meta, Value{v});
    meta += '\n';
  }
  write_file(dir / "metadata.csv", meta);
  written.push_back(dir / "metadata.csv");
  return written;
}

}  // namespace wmr::telemetry
