#pragma once
/// @file A bus message as one row of a recording table, and back (docs/TELEMETRY.md).
///
/// Columns follow the bus field tables (IDL order), nested structs flattened "outer.inner":
/// floating point → REAL (the exact double), integers, booleans → INTEGER, enums → TEXT by name,
/// strings → TEXT, sequences → TEXT holding JSON. decode(encode(m)) == m for every topic type.

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "wmr/bus/messages.hpp"
#include "wmr/bus/reflection.hpp"

namespace wmr::telemetry {

/// One cell: NULL, INTEGER, REAL or TEXT.
using Value = std::variant<std::monostate, std::int64_t, double, std::string>;

enum class ColumnType { kInteger, kReal, kText };

struct Column {
  std::string name;
  ColumnType type = ColumnType::kText;
};

/// A recording is not what the reader expected (also a cell of the wrong type).
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

template <class T>
struct IsBoundedString : std::false_type {};
template <std::size_t N>
struct IsBoundedString<bus::BoundedString<N>> : std::true_type {};

/// The enum value whose to_string is `name` (enums of the bus count from 0).
template <class E>
E enum_from_string(std::string_view name, const std::string& column) {
  using U = std::underlying_type_t<E>;
  for (U i = 0; i < 64; ++i) {
    const auto e = static_cast<E>(i);
    const std::string_view s = bus::to_string(e);
    if (s == name) return e;
    if (s.empty() || s == "unknown" || s == "?") break;
  }
  throw RecordingError(column + " = '" + std::string(name) + "': not a known value");
}

template <class M>
constexpr ColumnType column_type() {
  if constexpr (std::is_floating_point_v<M>) {
    return ColumnType::kReal;
  } else if constexpr (std::is_integral_v<M>) {
    return ColumnType::kInteger;  // bool too
  } else {
    return ColumnType::kText;  // enums, strings, sequences
  }
}

template <class M>
nlohmann::json to_json(const M& v) {
  if constexpr (bus::Reflected<M>) {
    nlohmann::json o = nlohmann::json::object();
    bus::for_each_field(
        v, [&](std::string_view name, const auto& m) { o[std::string(name)] = to_json(m); });
    return o;
  } else if constexpr (bus::detail::IsVector<M>::value) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : v) a.push_back(to_json(e));
    return a;
  } else if constexpr (IsBoundedString<M>::value) {
    return std::string(v.view());
  } else if constexpr (std::is_enum_v<M>) {
    return std::string(bus::to_string(v));
  } else {
    return v;
  }
}

template <class M>
void from_json(const nlohmann::json& j, M& v, const std::string& where) {
  if constexpr (bus::Reflected<M>) {
    if (!j.is_object()) throw RecordingError(where + ": expected a JSON object");
    std::apply(
        [&](const auto&... fs) {
          (
              [&](const auto& f) {
                const std::string key(f.name);
                if (!j.contains(key)) throw RecordingError(where + ": no '" + key + "'");
                from_json(j.at(key), v.*(f.member), where + "." + key);
              }(fs),
              ...);
        },
        fields_of(static_cast<const M*>(nullptr)));
  } else if constexpr (bus::detail::IsVector<M>::value) {
    if (!j.is_array()) throw RecordingError(where + ": expected a JSON array");
    v.clear();
    for (const auto& e : j) {
      typename M::value_type x{};
      from_json(e, x, where + "[]");
      v.push_back(std::move(x));
    }
  } else if constexpr (IsBoundedString<M>::value) {
    if (!j.is_string() || !v.assign(j.get<std::string>()))
      throw RecordingError(where + ": expected a string of at most " + std::to_string(M::kMaxSize) +
                           " characters");
  } else if constexpr (std::is_enum_v<M>) {
    if (!j.is_string()) throw RecordingError(where + ": expected a name");
    v = enum_from_string<M>(j.get<std::string>(), where);
  } else if constexpr (std::is_same_v<M, bool>) {
    if (!j.is_boolean()) throw RecordingError(where + ": expected true or false");
    v = j.get<bool>();
  } else {
    if (!j.is_number()) throw RecordingError(where + ": expected a number");
    v = j.get<M>();
  }
}

template <bus::Reflected S>
void append_columns(std::vector<Column>& out, const std::string& prefix) {
  std::apply(
      [&](const auto&... fs) {
        (
            [&](const auto& f) {
              using M = std::remove_cvref_t<decltype(std::declval<const S&>().*(f.member))>;
              const std::string name = prefix + std::string(f.name);
              if constexpr (bus::Reflected<M>) {
                append_columns<M>(out, name + ".");
              } else {
                out.push_back({name, column_type<M>()});
              }
            }(fs),
            ...);
      },
      fields_of(static_cast<const S*>(nullptr)));
}

template <bus::Reflected S>
void append_values(std::vector<Value>& out, const S& s) {
  bus::for_each_field(s, [&](std::string_view, const auto& m) {
    using M = std::remove_cvref_t<decltype(m)>;
    if constexpr (bus::Reflected<M>) {
      append_values(out, m);
    } else if constexpr (std::is_floating_point_v<M>) {
      out.emplace_back(static_cast<double>(m));
    } else if constexpr (std::is_integral_v<M>) {
      out.emplace_back(static_cast<std::int64_t>(m));
    } else if constexpr (IsBoundedString<M>::value) {
      out.emplace_back(std::string(m.view()));
    } else if constexpr (std::is_enum_v<M>) {
      out.emplace_back(std::string(bus::to_string(m)));
    } else {
      out.emplace_back(to_json(m).dump());
    }
  });
}

template <bus::Reflected S>
void read_values(std::span<const Value> row, std::size_t& i, const std::vector<Column>& cols,
                 S& s) {
  std::apply(
      [&](const auto&... fs) {
        (
            [&](const auto& f) {
              using M = std::remove_cvref_t<decltype(s.*(f.member))>;
              M& m = s.*(f.member);
              if constexpr (bus::Reflected<M>) {
                read_values(row, i, cols, m);
              } else {
                const std::string& name = cols.at(i).name;
                const Value& v = row[i++];
                if constexpr (std::is_floating_point_v<M>) {
                  if (const auto* d = std::get_if<double>(&v)) {
                    m = static_cast<M>(*d);
                  } else if (const auto* n = std::get_if<std::int64_t>(&v)) {
                    m = static_cast<M>(*n);  // SQLite stores a whole REAL as it likes
                  } else if (std::holds_alternative<std::monostate>(v)) {
                    m = std::nan("");  // SQLite keeps a NaN as NULL
                  } else {
                    throw RecordingError(name + ": expected a number");
                  }
                } else if constexpr (std::is_integral_v<M>) {
                  const auto* n = std::get_if<std::int64_t>(&v);
                  if (n == nullptr) throw RecordingError(name + ": expected an integer");
                  m = static_cast<M>(*n);
                } else {
                  const auto* t = std::get_if<std::string>(&v);
                  if (t == nullptr) throw RecordingError(name + ": expected text");
                  if constexpr (IsBoundedString<M>::value) {
                    if (!m.assign(*t))
                      throw RecordingError(name + ": longer than " + std::to_string(M::kMaxSize));
                  } else if constexpr (std::is_enum_v<M>) {
                    m = enum_from_string<M>(*t, name);
                  } else {
                    const auto j = nlohmann::json::parse(*t, nullptr, /*allow_exceptions=*/false);
                    if (j.is_discarded()) throw RecordingError(name + ": not JSON: " + *t);
                    from_json(j, m, name);
                  }
                }
              }
            }(fs),
            ...);
      },
      fields_of(static_cast<const S*>(nullptr)));
}

}  // namespace detail

/// The columns of a message type, in IDL order (without the recorder's own `recv_ns`).
template <bus::Reflected T>
std::vector<Column> columns() {
  std::vector<Column> out;
  detail::append_columns<T>(out, "");
  return out;
}

/// `m` as one row, in the order of columns<T>().
template <bus::Reflected T>
std::vector<Value> encode(const T& m) {
  std::vector<Value> out;
  detail::append_values(out, m);
  return out;
}

/// The message of a row in the order of columns<T>().
/// @throws RecordingError naming the column when a cell does not fit the field.
template <bus::Reflected T>
T decode(std::span<const Value> row) {
  static const std::vector<Column> cols = columns<T>();
  if (row.size() != cols.size()) {
    throw RecordingError("a " + std::string(T::kTypeName) + " row has " +
                         std::to_string(row.size()) + " cells, expected " +
                         std::to_string(cols.size()));
  }
  T m{};
  std::size_t i = 0;
  detail::read_values(row, i, cols, m);
  return m;
}

}  // namespace wmr::telemetry
