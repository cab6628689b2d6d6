#pragma once
/// @file A thin RAII layer over the SQLite C API (internal to libs/telemetry).

#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wmr/telemetry/codec.hpp"

namespace wmr::telemetry::sql {

/// An open database. Errors throw RecordingError with the file name and SQLite's message.
class Db {
 public:
  Db() = default;
  Db(const std::filesystem::path& path, int flags);
  ~Db();
  Db(Db&& o) noexcept : db_(std::exchange(o.db_, nullptr)), path_(std::move(o.path_)) {}
  Db& operator=(Db&& o) noexcept;
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const std::string& sql);
  /// How long a statement waits for another connection's lock before it fails (default 5 s).
  void busy_timeout(std::chrono::milliseconds t);
  [[nodiscard]] sqlite3* get() const { return db_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[noreturn]] void fail(std::string_view what) const;

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

/// A prepared statement.
class Stmt {
 public:
  Stmt(const Db& db, const std::string& sql);
  ~Stmt();
  Stmt(Stmt&& o) noexcept : db_(o.db_), st_(std::exchange(o.st_, nullptr)) {}
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& operator=(Stmt&&) = delete;

  void bind_value(int i, const Value& v);  ///< 1-based
  void bind(int i, std::string_view text);
  void bind(int i, std::int64_t n);
  /// Runs one step: true while a row is available.
  bool step();
  void reset();
  [[nodiscard]] int columns() const;
  [[nodiscard]] std::string column_name(int i) const;
  [[nodiscard]] Value value(int i) const;
  [[nodiscard]] std::int64_t integer(int i) const;
  [[nodiscard]] std::string text(int i) const;

 private:
  const Db* db_;
  sqlite3_stmt* st_ = nullptr;
};

/// `name` as an SQL identifier ("..." with doubled quotes).
std::string quote(std::string_view name);

}  // namespace wmr::telemetry::sql
