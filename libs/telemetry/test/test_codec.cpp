// A message as a row and back, for every topic type.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "wmr/telemetry/codec.hpp"

namespace wmr::telemetry {
namespace {

bus::Task sample_task() {
  bus::Task t;
  t.robot = "mario";
  t.task_id = 7;
  t.step = 2;
  t.steps_total = 3;
  t.start_period = 1234;
  t.label = "park, \"carefully\"";
  t.kind = bus::TaskKind::kPosture;
  t.law = "dfl_posture";
  t.params = {{bus::Name("k1"), 0.1}, {bus::Name("k2"), -2.5e-7}};
  t.goal = {-1.0, 0.25, 3.141592653589793};
  t.trajectory.type = "spline";
  t.trajectory.timing = "rest_to_rest";
  t.trajectory.params = {{bus::Name("duration"), 20.0}};
  t.trajectory.waypoints = {{0.0, 0.0, 0.0}, {1.0 / 3.0, 2.0, -0.5}};
  t.trajectory.backward = true;
  t.has_xi0 = true;
  t.xi0 = -0.15;
  t.timeout_s = 60.0;
  t.timeout_fails = true;
  t.terminal_bounds = true;
  t.within_distance_m = 0.002;
  return t;
}

TEST(Codec, ColumnsFlattenNestedStructsInIdlOrder) {
  const auto cols = columns<bus::Task>();
  std::vector<std::string> names;
  for (const auto& c : cols) names.push_back(c.name);
  ASSERT_GE(names.size(), 12u);
  EXPECT_EQ(names[0], "robot");
  EXPECT_NE(std::find(names.begin(), names.end(), "goal.theta"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "trajectory.waypoints"), names.end());
  for (const auto& c : cols) {
    if (c.name == "goal.x") {
      EXPECT_EQ(c.type, ColumnType::kReal);
    } else if (c.name == "kind") {
      EXPECT_EQ(c.type, ColumnType::kText);
    } else if (c.name == "step" || c.name == "has_xi0") {
      EXPECT_EQ(c.type, ColumnType::kInteger);
    }
  }
}

TEST(Codec, TaskRoundTripsExactly) {
  const bus::Task t = sample_task();
  const auto row = encode(t);
  ASSERT_EQ(row.size(), columns<bus::Task>().size());
  EXPECT_EQ(decode<bus::Task>(row), t);
}

// Every field of a message set to a value no other field has (a counter), nested structs and
// sequences (two elements each) included, so that a dropped, swapped or mistyped column is seen.
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsBounded : std::false_type {};
template <std::size_t N>
struct IsBounded<bus::BoundedString<N>> : std::true_type {};

template <class T>
void fill_distinct(T& v, int& n) {
  if constexpr (bus::Reflected<T>) {
    std::apply([&](const auto&... fs) { (fill_distinct(v.*(fs.member), n), ...); },
               fields_of(static_cast<const T*>(nullptr)));
  } else if constexpr (std::is_same_v<T, bool>) {
    v = true;  // the default is false
  } else if constexpr (std::is_enum_v<T>) {
    v = static_cast<T>(1 + n++ % 2);  // valid and not the default
  } else if constexpr (std::is_integral_v<T>) {
    v = static_cast<T>(100 + n++);  // fits an octet for the few fields there are
  } else if constexpr (std::is_floating_point_v<T>) {
    ++n;
    v = n + 1.0 / 3.0 + 1e-7 * n;  // not a short decimal
  } else if constexpr (IsBounded<T>::value) {
    v = ("f" + std::to_string(n++)).c_str();
  } else if constexpr (IsVector<T>::value) {
    v.resize(2);
    for (auto& e : v) fill_distinct(e, n);
  } else {
    static_assert(sizeof(T) == 0, "a field type the filler does not know");
  }
}

template <std::size_t I = 0>
void round_trip_every_type(int& types) {
  if constexpr (I < std::tuple_size_v<bus::AllMessages>) {
    using T = std::tuple_element_t<I, bus::AllMessages>;
    T m{};
    int n = 0;
    fill_distinct(m, n);
    EXPECT_FALSE(m == T{}) << T::kTypeName;
    const auto row = encode(m);
    EXPECT_EQ(row.size(), columns<T>().size()) << T::kTypeName;
    EXPECT_EQ(decode<T>(row), m) << T::kTypeName;
    ++types;
    round_trip_every_type<I + 1>(types);
  }
}

TEST(Codec, EveryTopicTypeEveryFieldDistinctRoundTrips) {
  int types = 0;
  round_trip_every_type(types);
  EXPECT_EQ(types, static_cast<int>(std::tuple_size_v<bus::AllMessages>));
  EXPECT_GE(types, 10);  // the 9 of issue 17 and robot_status
}

TEST(Codec, EveryTopicTypeRoundTrips) {
  bus::ControlState cs;
  cs.robot = "r2";
  cs.seq = 99;
  cs.law = "polar";
  cs.status = 3;
  cs.e1 = 0.1 + 0.2;  // not a short decimal
  cs.sigma = 1.0;
  EXPECT_EQ(decode<bus::ControlState>(encode(cs)), cs);
  bus::TaskStatus st;
  st.robot = "mario";
  st.source = "controller";
  st.state = bus::TaskState::kCancelled;
  st.message.assign_truncated("terminal_bounds");
  EXPECT_EQ(decode<bus::TaskStatus>(encode(st)), st);
  bus::Clock c{42, 2'100'000'000, 42, false, {3, 999}};
  EXPECT_EQ(decode<bus::Clock>(encode(c)), c);
  bus::EncoderSample e;
  e.seq = 4'000'000'000u;
  e.ticks_right = 65535;
  e.dphi_left = -1e-300;
  EXPECT_EQ(decode<bus::EncoderSample>(encode(e)), e);
  bus::WheelCommand w;
  w.stamp_ns = -5;
  w.omega_right = 20.0;
  EXPECT_EQ(decode<bus::WheelCommand>(encode(w)), w);
}

bus::RobotStatus sample_status() {
  bus::RobotStatus s;
  s.robot = "mario";
  s.seq = 4'000'000'001u;
  s.stamp_ns = 1'700'000'000'123'456'789;
  s.period = 123'456;
  s.driver = "serial";
  s.device = "/dev/ttyUSB0";
  s.link_state = bus::kLinkDown;
  s.link_reason = "/dev/ttyUSB0: no encoder frame for 0.5 s, \"unplugged\"?";
  s.accepted = 5'000'000'000ULL;  // above 2^32
  s.non_finite = 101;
  s.out_of_range = 102;
  s.out_of_sequence = 103;
  s.stale = 104;
  s.watchdog_stops = 105;
  s.estopped = 118;
  s.limited = 119;
  s.estop_engaged = true;
  s.estop_period = 120;
  s.estop_seq = 121;
  s.estop_source = "estop@console";
  s.frames_rx = 106;
  s.frames_tx = 107;
  s.bytes_rx = 108;
  s.bytes_tx = 109;
  s.crc_errors = 110;
  s.bad_frames = 111;
  s.resyncs = 112;
  s.seq_gaps = 113;
  s.duplicates = 114;
  s.frames_lost = 115;
  s.superseded = 116;
  s.link_downs = 117;
  s.reconnects = 0xF000'0000'0000'0012ULL;  // above 2^63: SQLite's INTEGER is signed
  return s;
}

TEST(Codec, RobotStatusColumnsAreTheIdlFields) {
  const std::vector<std::string> idl = {"robot",         "seq",
                                        "stamp_ns",      "period",
                                        "driver",        "device",
                                        "link_state",    "link_reason",
                                        "accepted",      "non_finite",
                                        "out_of_range",  "out_of_sequence",
                                        "stale",         "watchdog_stops",
                                        "estopped",      "limited",
                                        "estop_engaged", "estop_period",
                                        "estop_seq",     "estop_source",
                                        "frames_rx",     "frames_tx",
                                        "bytes_rx",      "bytes_tx",
                                        "crc_errors",    "bad_frames",
                                        "resyncs",       "seq_gaps",
                                        "duplicates",    "frames_lost",
                                        "superseded",    "link_downs",
                                        "reconnects"};
  const auto cols = columns<bus::RobotStatus>();
  std::vector<std::string> names;
  for (const auto& c : cols) names.push_back(c.name);
  EXPECT_EQ(names, idl);
  for (const auto& c : cols) {
    const bool text = c.name == "robot" || c.name == "driver" || c.name == "device" ||
                      c.name == "link_reason" || c.name == "estop_source";
    EXPECT_EQ(c.type, text ? ColumnType::kText : ColumnType::kInteger) << c.name;
  }
}

TEST(Codec, RobotStatusRoundTripsEveryField) {
  const bus::RobotStatus s = sample_status();
  const auto row = encode(s);
  ASSERT_EQ(row.size(), columns<bus::RobotStatus>().size());
  // Every field has its own value: a swapped or dropped column would be seen. The two flags
  // (link_state down, estop_engaged) can only be 1, both away from their default 0.
  const auto cols = columns<bus::RobotStatus>();
  auto flag = [&](std::size_t i) {
    return cols[i].name == "link_state" || cols[i].name == "estop_engaged";
  };
  for (std::size_t i = 0; i < row.size(); ++i) {
    for (std::size_t j = i + 1; j < row.size(); ++j) {
      if (flag(i) && flag(j)) continue;
      EXPECT_NE(row[i], row[j]) << i << " " << j;
    }
  }
  EXPECT_EQ(std::get<std::int64_t>(row[1]), 4'000'000'001);
  const auto back = decode<bus::RobotStatus>(row);
  EXPECT_EQ(bus::differences(s, back), std::vector<std::string>{});
  EXPECT_EQ(back.reconnects, 0xF000'0000'0000'0012ULL);
}

TEST(Codec, NullReadsBackAsNan) {
  bus::Pose p;
  p.x = std::nan("");
  auto row = encode(p);
  for (auto& v : row) {
    if (const auto* d = std::get_if<double>(&v); d != nullptr && std::isnan(*d))
      v = std::monostate{};
  }
  EXPECT_TRUE(std::isnan(decode<bus::Pose>(row).x));
}

TEST(Codec, BadCellsAreNamed) {
  auto row = encode(sample_task());
  const auto cols = columns<bus::Task>();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].name == "kind") row[i] = std::string("reverse");
  }
  try {
    (void)decode<bus::Task>(row);
    FAIL() << "a bad enum name must be refused";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("kind = 'reverse'"), std::string::npos) << e.what();
  }
  row = encode(sample_task());
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].name == "params") row[i] = std::string("[{\"name\": 3}]");
  }
  EXPECT_THROW((void)decode<bus::Task>(row), RecordingError);
  row.pop_back();
  EXPECT_THROW((void)decode<bus::Task>(row), RecordingError);
}

}  // namespace
}  // namespace wmr::telemetry
