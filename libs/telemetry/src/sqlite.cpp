#include "sqlite.hpp"

#include <cerrno>
#include <cstring>

namespace wmr::telemetry::sql {

Db::Db(const std::filesystem::path& path, int flags) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(path.string() + ": cannot open: " + msg);
  }
  sqlite3_busy_timeout(db_, 5000);
}

Db::~Db() {
  sqlite3_close(db_);
}

Db& Db::operator=(Db&& o) noexcept {
  if (this != &o) {
    sqlite3_close(db_);
    db_ = std::exchange(o.db_, nullptr);
    path_ = std::move(o.path_);
  }
  return *this;
}

void Db::fail(std::string_view what) const {
  const int code = sqlite3_errcode(db_);
  std::string msg = path_.string() + ": " + std::string(what) + ": " + sqlite3_errmsg(db_);
  if (code == SQLITE_NOTADB) msg += " (not an SQLite file: is this a wmr recording?)";
  if (code == SQLITE_CORRUPT) msg += " (the file is truncated or damaged)";
  const int os_error = sqlite3_system_errno(db_);
  if (code == SQLITE_FULL || (code == SQLITE_IOERR && (os_error == ENOSPC || os_error == EFBIG))) {
    msg += " (the disk is full or a file-size limit was reached: " +
           std::string(std::strerror(os_error != 0 ? os_error : ENOSPC)) + ")";
  } else if (code == SQLITE_IOERR) {
    msg += " (an I/O error: the disk is full, at a file-size limit, or failing" +
           (os_error != 0 ? ": " + std::string(std::strerror(os_error)) : std::string()) + ")";
  }
  if (code == SQLITE_BUSY || code == SQLITE_LOCKED) msg += " (another process holds a lock on it)";
  if (code == SQLITE_READONLY) msg += " (it cannot be written: permissions or a read-only disk)";
  throw RecordingError(msg);
}

void Db::busy_timeout(std::chrono::milliseconds t) {
  sqlite3_busy_timeout(db_, static_cast<int>(t.count()));
}

void Db::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    sqlite3_free(err);
    fail(sql.substr(0, 60));
  }
}

Stmt::Stmt(const Db& db, const std::string& sql) : db_(&db) {
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
    db.fail(sql.substr(0, 80));
}

Stmt::~Stmt() {
  sqlite3_finalize(st_);
}

void Stmt::bind_value(int i, const Value& v) {
  int rc = SQLITE_OK;
  if (const auto* n = std::get_if<std::int64_t>(&v)) {
    rc = sqlite3_bind_int64(st_, i, *n);
  } else if (const auto* d = std::get_if<double>(&v)) {
    rc = sqlite3_bind_double(st_, i, *d);
  } else if (const auto* t = std::get_if<std::string>(&v)) {
    rc = sqlite3_bind_text(st_, i, t->data(), static_cast<int>(t->size()), SQLITE_TRANSIENT);
  } else {
    rc = sqlite3_bind_null(st_, i);
  }
  if (rc != SQLITE_OK) db_->fail("bind");
}

void Stmt::bind(int i, std::string_view text) {
  if (sqlite3_bind_text(st_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT) !=
      SQLITE_OK)
    db_->fail("bind");
}

void Stmt::bind(int i, std::int64_t n) {
  if (sqlite3_bind_int64(st_, i, n) != SQLITE_OK) db_->fail("bind");
}

bool Stmt::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail("step");
}

void Stmt::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}

int Stmt::columns() const {
  return sqlite3_column_count(st_);
}

std::string Stmt::column_name(int i) const {
  return sqlite3_column_name(st_, i);
}

Value Stmt::value(int i) const {
  switch (sqlite3_column_type(st_, i)) {
    case SQLITE_INTEGER:
      return static_cast<std::int64_t>(sqlite3_column_int64(st_, i));
    case SQLITE_FLOAT:
      return sqlite3_column_double(st_, i);
    case SQLITE_TEXT:
    case SQLITE_BLOB:
      return text(i);
    default:
      return std::monostate{};
  }
}

std::int64_t Stmt::integer(int i) const {
  return sqlite3_column_int64(st_, i);
}

std::string Stmt::text(int i) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, i));
  return p == nullptr ? std::string()
                      : std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(st_, i)));
}

std::string quote(std::string_view name) {
  std::string out = "\"";
  for (char c : name) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace wmr::telemetry::sql
