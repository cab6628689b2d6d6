// wmr-recording-check: reads a recording with libs/telemetry's typed reader, every topic as its
// message type, and prints "table samples" per topic. Checks that a file (here: the Python
// fixture of tools/plot/make_fixture_recording.py) is a recording the C++ side reads as well.
//
//   wmr-recording-check RUN.db [ROBOT]      exit 0 read, 2 refused (the reader's message)

#include <iostream>
#include <string>

#include "wmr/bus/messages.hpp"
#include "wmr/telemetry/reader.hpp"

namespace {

template <typename T>
void check(const wmr::telemetry::Recording& rec, const std::string& robot,
           const std::string& topic) {
  const auto rows = rec.read<T>(robot, topic);
  const auto& summary = rec.topic(robot, topic);
  if (rows.size() != summary.samples) {
    throw wmr::telemetry::RecordingError(summary.table + ": " + std::to_string(rows.size()) +
                                         " rows read, topics.samples says " +
                                         std::to_string(summary.samples));
  }
  std::cout << summary.table << " " << rows.size() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: wmr-recording-check RUN.db [ROBOT]\n";
    return 2;
  }
  const std::string robot = argc == 3 ? argv[2] : "mario";
  try {
    const auto rec = wmr::telemetry::Recording::open(argv[1]);
    for (const char* key : {"format", "period_s", "v_max", "omega_max", "robots", "laws"})
      std::cout << key << " = " << rec.meta(key) << "\n";
    namespace bus = wmr::bus;
    check<bus::Clock>(rec, robot, "clock");
    check<bus::GroundTruth>(rec, robot, "ground_truth");
    check<bus::Pose>(rec, robot, "pose");
    check<bus::ReferenceSample>(rec, robot, "reference");
    check<bus::ControlState>(rec, robot, "control_state");
    check<bus::Task>(rec, robot, "task");
    check<bus::TaskStatus>(rec, robot, "task_status");
    check<bus::WheelCommand>(rec, robot, "wheel_cmd");
    check<bus::EncoderSample>(rec, robot, "encoders");
    check<bus::RobotStatus>(rec, robot, "robot_status");
    check<bus::EmergencyStop>(rec, robot, "emergency_stop");
  } catch (const std::exception& e) {
    std::cerr << "wmr-recording-check: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
