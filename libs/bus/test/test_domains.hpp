#pragma once
/// @file The DDS domain id of every bus test, in one table, so that `ctest -j2` never puts two
/// tests on the same ports (7400 + 250·id). A test that runs once per backend adds
/// kCycloneOffset on cyclonedds. Ids 120–232 are free for tests outside libs/bus (components,
/// tests/): keep a table like this one there and do not reuse these.

#include <cstdint>

namespace wmr::bus::test {

inline constexpr std::uint32_t kCycloneOffset = 40;

enum Domain : std::uint32_t {
  // test_suite.cpp (registered once per backend): 1..39 on fastdds, 41..79 on cyclonedds
  kSuiteEveryType = 1,
  kSuiteCallback = 2,
  kSuiteKeepLast = 3,
  kSuiteLateJoiner = 4,
  kSuiteDeadline = 5,
  kSuiteLifespan = 6,
  kSuiteIncompatibleQos = 7,
  kSuiteEvents = 8,
  kSuiteUnknownProfile = 9,
  kSuiteTopicTypeClash = 10,
  kSuiteTypeMismatch = 11,
  kSuiteMalformedQos = 12,
  kSuiteMissingFile = 13,
  kSuiteNonLoopback = 14,
  kSuiteParticipantProfile = 15,
  kSuiteOversized = 16,
  kSuiteWaitTimeout = 17,
  kSuiteLifetime = 18,
  kSuiteFlow = 19,
  kSuiteKeyedInstances = 20,
  kSuiteAcks = 21,
  kSuiteRobotStatus = 22,
  kSuiteDiscoveredEndpoints = 23,
  kSuiteIntraLocal = 24,
  kSuiteIntraRemote = 25,
  kSuiteIntraQos = 26,
  kSuiteIntraLate = 27,
  kSuiteLast = 39,
  // test_interop.cpp
  kInteropFastToCyclone = 81,
  kInteropCycloneToFast = 82,
  kInteropRadio = 83,
  kInteropRobotStatus = 84,
  kInteropParticipantNames = 85,
  kInteropDiscoveredEndpoints = 86,
  // test_fastdds.cpp
  kFastFlowMeasured = 90,
  kFastFlowUnlimited = 91,
  kFastGuard = 92,
  kFastShmZombie = 93,
  // test_cyclonedds.cpp
  kCycloneTwoConfigs = 95,
  // multi-process: wmr-bench-latency smoke test uses 100..109
  kBenchSmoke = 100,
};

static_assert(kSuiteLast + kCycloneOffset < kInteropFastToCyclone);

}  // namespace wmr::bus::test
