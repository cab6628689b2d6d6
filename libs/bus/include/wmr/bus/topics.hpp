#pragma once
/// @file Topic names and their default QoS profiles (ARCHITECTURE.md, "Topics"). Every topic is
/// per robot: its DDS name is "<robot>/<topic>", e.g. "mario/wheel_cmd".

#include <array>
#include <string>
#include <string_view>

#include "wmr/bus/messages.hpp"

namespace wmr::bus {

/// QoS profile names, defined in deploy/qos/ for each vendor (docs/BUS.md).
namespace qos {
inline constexpr std::string_view kRadio = "radio";  ///< best effort, keep last 1, deadline
inline constexpr std::string_view kRadioFlow =
    "radio_flow";                                            ///< radio + flow controller (Fast DDS)
inline constexpr std::string_view kState = "state";          ///< reliable, keep last 1, transient
inline constexpr std::string_view kCommand = "command";      ///< reliable, deep, transient local
inline constexpr std::string_view kTelemetry = "telemetry";  ///< reliable, deep, volatile
/// reliable, keep all, transient local: every per-period topic in lockstep mode
/// (docs/COMPONENTS.md)
inline constexpr std::string_view kLockstep = "lockstep";
/// Readers of the live tools (wmr topic echo/hz, wmr-bridge): best effort, volatile, no deadline,
/// lease infinite: matches every writer, never slows one down.
inline constexpr std::string_view kMonitor = "monitor";
/// reliable, keep last 1, transient local, lease infinite: matches every reliable
/// transient-local writer and gets its newest sample at once.
inline constexpr std::string_view kMonitorLatched = "monitor_latched";
}  // namespace qos

/// Topic suffixes.
namespace topics {
inline constexpr std::string_view kWheelCmd = "wheel_cmd";
inline constexpr std::string_view kEncoders = "encoders";
inline constexpr std::string_view kGroundTruth = "ground_truth";
inline constexpr std::string_view kPose = "pose";
inline constexpr std::string_view kReference = "reference";
inline constexpr std::string_view kControlState = "control_state";
inline constexpr std::string_view kTask = "task";
inline constexpr std::string_view kTaskStatus = "task_status";
inline constexpr std::string_view kClock = "clock";
inline constexpr std::string_view kRobotStatus = "robot_status";
inline constexpr std::string_view kEmergencyStop = "emergency_stop";
}  // namespace topics

/// The kinds of DDS Security identity (docs/SECURITY.md): a component's kind is its executable's
/// name without "wmr-"; the tools have their own. Permissions are generated per kind from the
/// `publishers` column of kTopicTable; every identity may subscribe to every topic.
namespace kinds {
inline constexpr std::string_view kRobot = "robot";
inline constexpr std::string_view kOdometry = "odometry";
inline constexpr std::string_view kPlanner = "planner";
inline constexpr std::string_view kController = "controller";
inline constexpr std::string_view kSupervisor = "supervisor";
inline constexpr std::string_view kRecorder = "recorder";  ///< subscribes only
inline constexpr std::string_view kReplay = "replay";    ///< publishes only what the recorder kept
inline constexpr std::string_view kEstop = "estop";      ///< the emergency stop tool
inline constexpr std::string_view kMonitor = "monitor";  ///< live tools, subscribe only
}  // namespace kinds

/// One row of the topic table.
struct TopicInfo {
  std::string_view suffix;   ///< e.g. "wheel_cmd"
  MessageKind kind;          ///< its type
  std::string_view profile;  ///< its QoS profile
  /// One sample per control period (seq = k): in lockstep it uses the keep-all `lockstep` profile
  /// instead (component::Context::qos). False for task, task_status and robot_status, which keep
  /// their profile in both modes.
  bool per_period;
  /// A command topic: it makes something move or decides when (wheel_cmd, task, clock,
  /// emergency_stop). `wmr replay` leaves these out unless asked (--with-commands), and then
  /// refuses when a robot is on the domain; the `replay` identity may not publish them
  /// (docs/SECURITY.md).
  bool command;
  /// The kinds of identity that may publish it under DDS Security (kinds::; "" = none); the
  /// `replay` kind besides may publish every topic that is not a command.
  std::array<std::string_view, 2> publishers;
};

/// Every topic of the system, with its type and profile (the table of ARCHITECTURE.md).
// One row per topic, read as a table.
// clang-format off
inline constexpr std::array<TopicInfo, 11> kTopicTable{{
    // suffix               type                            profile          per_period command publishers
    {topics::kWheelCmd,     MessageKind::kWheelCommand,     qos::kRadio,     true,  true,  {kinds::kController, ""}},
    {topics::kEncoders,     MessageKind::kEncoderSample,    qos::kRadio,     true,  false, {kinds::kRobot, ""}},
    {topics::kGroundTruth,  MessageKind::kGroundTruth,      qos::kTelemetry, true,  false, {kinds::kRobot, ""}},
    {topics::kPose,         MessageKind::kPose,             qos::kState,     true,  false, {kinds::kOdometry, ""}},
    {topics::kReference,    MessageKind::kReferenceSample,  qos::kState,     true,  false, {kinds::kPlanner, ""}},
    {topics::kControlState, MessageKind::kControlState,     qos::kTelemetry, true,  false, {kinds::kController, ""}},
    {topics::kTask,         MessageKind::kTask,             qos::kCommand,   false, true,  {kinds::kSupervisor, ""}},
    {topics::kTaskStatus,   MessageKind::kTaskStatus,       qos::kCommand,   false, false, {kinds::kController, kinds::kSupervisor}},
    {topics::kClock,        MessageKind::kClock,            qos::kCommand,   true,  true,  {kinds::kRobot, ""}},
    {topics::kRobotStatus,  MessageKind::kRobotStatus,      qos::kState,     false, false, {kinds::kRobot, ""}},
    {topics::kEmergencyStop, MessageKind::kEmergencyStop,   qos::kState,     false, true,  {kinds::kEstop, ""}},
}};
// clang-format on

/// The row of `suffix`, or nullptr.
constexpr const TopicInfo* find_topic(std::string_view suffix) {
  for (const auto& t : kTopicTable)
    if (t.suffix == suffix) return &t;
  return nullptr;
}

/// The reader profile of a live tool that only watches `info`'s topic (wmr-bridge; `wmr topic
/// echo` before it has seen a writer): `monitor_latched` where the table's writers keep their
/// newest value for late joiners (`state`, `command`), else `monitor`. Either matches the
/// topic's writers in both modes and never slows one down.
std::string_view monitor_profile(const TopicInfo& info) noexcept;

/// True for 1..kRobotNameMax characters of [A-Za-z0-9_], starting with a letter.
bool is_valid_robot_name(std::string_view robot) noexcept;

/// "<robot>/<suffix>".
/// @throws std::invalid_argument if `robot` is not a valid robot name or `suffix` is empty or
///         contains '/'.
std::string topic_name(std::string_view robot, std::string_view suffix);

}  // namespace wmr::bus
