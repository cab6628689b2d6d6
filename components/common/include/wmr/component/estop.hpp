#pragma once
/// @file The emergency stop as the robot and the supervisor see it: the samples of
/// `<robot>/emergency_stop` (idl/emergency_stop.idl, QoS `state`, latched) folded into one state.
/// The newest sample wins by its stamp (the wall clock of the raise or release): several writers
/// may hold samples for the same robot — the operator who raised it, another who released it —
/// and a late joiner gets all of them, in any order. The stamp, not seq, orders them because
/// writers do not know each other's seq: a raise must win over every earlier release without
/// first discovering who released (docs/SECURITY.md). An equal stamp: engaged wins (a tie
/// stops), then the larger seq. A writer that leaves releases nothing: only a sample with
/// engaged = false does.

#include <cstdint>
#include <optional>
#include <string>

#include "wmr/bus/bus.hpp"

namespace wmr::component {

class EstopLatch {
 public:
  /// Folds `m` in. Returns true if the engaged state changed.
  bool update(const bus::EmergencyStop& m);
  [[nodiscard]] bool engaged() const { return newest_ && newest_->engaged; }
  /// The newest sample (none yet: never raised).
  [[nodiscard]] const std::optional<bus::EmergencyStop>& newest() const { return newest_; }
  /// "emergency stop by <source>: <reason>" (the supervisor's failure status), or "" if released.
  [[nodiscard]] std::string status() const;

 private:
  std::optional<bus::EmergencyStop> newest_;
};

}  // namespace wmr::component
