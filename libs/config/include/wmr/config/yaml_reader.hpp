#pragma once
/// @file Reading YAML files into validated structs with errors that name the file, the line and
/// the reason ("task.yaml:4: unknown key 'stepz' in the task file; expected one of: ..."). Shared
/// by task files (libs/config) and deployment files (tools/launch). Include only where yaml-cpp is
/// linked.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <string>

namespace wmr::config {

/// `Error` is the exception type thrown (constructible from a message).
template <class Error>
class YamlReader {
 public:
  explicit YamlReader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& why) const {
    const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
    throw Error(origin_ + ":" + (line > 0 ? std::to_string(line) : std::string("?")) + ": " + why);
  }

  /// Walks the whole document: every mapping has scalar keys, each at most once ("duplicate key
  /// 'law' (first at line 3)" at the second), nesting is at most kMaxDepth deep and the document
  /// (aliases expanded) has at most kMaxNodes nodes. yaml-cpp keeps both entries of a duplicated
  /// key, and `map["k"]` finds the first while iterating finds both: without this, one file would
  /// mean different things to different readers. Call it once, right after loading.
  static constexpr int kMaxDepth = 64;
  static constexpr std::size_t kMaxNodes = 100000;
  void check_document(const YAML::Node& root) const {
    std::size_t count = 0;
    check_node(root, 0, count);
  }

  /// `map` must be a mapping whose keys are all in `allowed` (`what` names it in messages).
  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& what) const {
    if (!map.IsMap()) fail(map, what + " must be a mapping");
    for (const auto& kv : map) {
      const auto key = kv.first.as<std::string>();
      if (allowed.count(key) == 0) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + key + "' in " + what + "; expected one of: " + list);
      }
    }
  }

  /// A finite number.
  double number(const YAML::Node& n, const std::string& what) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
      fail(n,
           what + " must be a number, got '" + (n.IsScalar() ? n.Scalar() : "a structure") + "'");
    }
    if (!std::isfinite(v)) fail(n, what + " = " + n.Scalar() + ": expected a finite number");
    return v;
  }

  /// An integer in [lo, hi], written in decimal digits. YAML 1.1 (and yaml-cpp) reads `010` as
  /// octal 8 and `0x10` as 16; a person writing `domain: 010` means ten or made a typo, so a
  /// leading zero is refused with a message saying so rather than guessed at.
  long integer(const YAML::Node& n, const std::string& what, long lo, long hi) const {
    const std::string range = "an integer " + std::to_string(lo) + ".." + std::to_string(hi);
    if (!n.IsScalar()) fail(n, what + " must be " + range + ", got a structure");
    const std::string& s = n.Scalar();
    std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    const bool digits = i < s.size() && s.find_first_not_of("0123456789", i) == std::string::npos;
    if (!digits) fail(n, what + " = '" + s + "': expected " + range + " in decimal digits");
    if (s.size() - i > 1 && s[i] == '0') {
      fail(n, what + " = '" + s + "': a leading zero is refused (YAML reads it as octal, " +
                  "not decimal); write it without the zero");
    }
    if (s.size() - i > 12) fail(n, what + " = '" + s + "': expected " + range);
    const long v = std::stol(s);
    if (v < lo || v > hi) fail(n, what + " = " + s + ": expected " + range);
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a string");
    return n.Scalar();
  }

  [[nodiscard]] const std::string& origin() const { return origin_; }

 private:
  void check_node(const YAML::Node& n, int depth, std::size_t& count) const {
    if (++count > kMaxNodes) {
      fail(n,
           "the document has more than " + std::to_string(kMaxNodes) + " nodes (aliases expanded)");
    }
    if (depth > kMaxDepth) fail(n, "nesting deeper than " + std::to_string(kMaxDepth));
    if (n.IsSequence()) {
      for (const auto& item : n) check_node(item, depth + 1, count);
    } else if (n.IsMap()) {
      std::map<std::string, int> seen;  // key -> first line
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) fail(kv.first, "a key must be a plain name, not a structure");
        const int line = kv.first.Mark().line + 1;
        const auto [it, fresh] = seen.emplace(kv.first.Scalar(), line);
        if (!fresh) {
          fail(kv.first, "duplicate key '" + kv.first.Scalar() + "' (first at line " +
                             std::to_string(it->second) + ", again at line " +
                             std::to_string(line) + ")");
        }
        check_node(kv.second, depth + 1, count);
      }
    }
  }

  std::string origin_;
};

}  // namespace wmr::config
