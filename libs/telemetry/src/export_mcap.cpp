// A recording as MCAP (reader.hpp, export_mcap): the CDR bytes DDS sends, the IDL as schema.
#include <algorithm>

#include "wmr/bus/cdr.hpp"
#include "wmr/bus/schema.hpp"
#include "wmr/telemetry/mcap.hpp"
#include "wmr/telemetry/reader.hpp"

namespace wmr::telemetry {

namespace {

/// One message waiting for its place in log-time order.
struct Pending {
  std::uint64_t log_time;
  std::uint16_t channel;
  std::uint32_t sequence;
  std::vector<std::uint8_t> data;
};

/// The kind of the message type named `type` ("wmr::msg::Pose").
/// @throws RecordingError naming the table when it is none of this wmr's.
bus::MessageKind kind_of(const std::string& type, const std::string& table) {
  for (unsigned k = 0; k < 256; ++k) {
    const auto kind = static_cast<bus::MessageKind>(k);
    const std::string_view name = bus::type_name(kind);
    if (name == "?") break;
    if (name == type) return kind;
  }
  throw RecordingError(table + ": type '" + type + "' is not a message type of this wmr");
}

/// Reads one topic's samples as CDR messages on `channel` (bus::dispatch calls it with the
/// topic's type; a functor, not a templated lambda: clang 14 crashes on those here).
struct ReadAsCdr {
  const Recording& rec;
  const TopicSummary& topic;
  std::uint16_t channel;
  std::vector<Pending>& out;

  template <class T>
  void operator()() const {
    for (const auto& st : rec.read<T>(topic.robot, topic.topic)) {
      std::uint32_t sequence = 0;
      if constexpr (requires { st.msg.seq; }) sequence = st.msg.seq;
      out.push_back({static_cast<std::uint64_t>(std::max<std::int64_t>(st.recv_ns, 0)), channel,
                     sequence, bus::to_cdr(st.msg)});
    }
  }
};

}  // namespace

McapExport export_mcap(const Recording& rec, const std::filesystem::path& out,
                       const std::vector<std::string>& tables, bool overwrite) {
  const std::vector<const TopicSummary*> chosen = rec.select(tables);
  // Everything is read (and refused, if it must be) before the file is created.
  std::vector<Pending> pending;
  struct ChannelSpec {
    std::string topic, type, qos;
    bus::MessageKind kind;
  };
  std::vector<ChannelSpec> specs;
  for (const TopicSummary* s : chosen) {
    const bus::MessageKind kind = kind_of(s->type, s->table);
    const auto channel = static_cast<std::uint16_t>(specs.size());
    specs.push_back({s->table, s->type, s->qos, kind});
    bus::dispatch(kind, ReadAsCdr{rec, *s, channel, pending});
  }
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.log_time < b.log_time; });

  McapWriter w(out, McapOptions{}, overwrite);
  std::map<bus::MessageKind, std::uint16_t> schema_ids;
  for (const ChannelSpec& c : specs) {
    auto it = schema_ids.find(c.kind);
    if (it == schema_ids.end()) {
      it =
          schema_ids.emplace(c.kind, w.add_schema(c.type, "omgidl", bus::idl_schema(c.kind))).first;
    }
    w.add_channel(it->second, c.topic, "cdr", {{"qos_profile", c.qos}});
  }
  std::map<std::string, std::string> meta(rec.metadata().begin(), rec.metadata().end());
  w.add_metadata("wmr-recording", meta);
  for (const Pending& p : pending) w.write(p.channel, p.sequence, p.log_time, p.log_time, p.data);
  w.close();
  return {w.messages(), w.bytes_written(), specs.size()};
}

}  // namespace wmr::telemetry
