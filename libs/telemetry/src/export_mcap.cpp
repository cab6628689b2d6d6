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
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    bus::dispatch(kind_of(*chosen[i]),
                  ReadAsCdr{rec, *chosen[i], static_cast<std::uint16_t>(i), pending});
  }
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.log_time < b.log_time; });

  McapWriter w(out, McapOptions{}, overwrite);
  std::map<bus::MessageKind, std::uint16_t> schema_ids;  // one schema per type
  for (const TopicSummary* t : chosen) {                 // channel i is chosen[i]
    const bus::MessageKind kind = kind_of(*t);
    auto it = schema_ids.find(kind);
    if (it == schema_ids.end()) {
      it = schema_ids.emplace(kind, w.add_schema(t->type, "omgidl", bus::idl_schema(kind))).first;
    }
    w.add_channel(it->second, t->table, "cdr", {{"qos_profile", t->qos}});
  }
  w.add_metadata("wmr-recording", rec.metadata());
  for (const Pending& p : pending) w.write(p.channel, p.sequence, p.log_time, p.log_time, p.data);
  w.close();
  return {w.messages(), w.bytes_written(), chosen.size()};
}

}  // namespace wmr::telemetry
