#include "wmr/component/estop.hpp"

#include <tuple>

namespace wmr::component {

bool EstopLatch::update(const bus::EmergencyStop& m) {
  const bool was = engaged();
  if (newest_) {
    const auto key = [](const bus::EmergencyStop& s) {
      return std::make_tuple(s.stamp_ns, s.engaged, s.seq);
    };
    if (key(m) <= key(*newest_)) return false;
  }
  newest_ = m;
  return engaged() != was;
}

std::string EstopLatch::status() const {
  if (!engaged()) return {};
  std::string s = "emergency stop by " + std::string(newest_->source.view());
  s += ": " +
       std::string(newest_->reason.view().empty() ? "(no reason given)" : newest_->reason.view());
  return s;
}

}  // namespace wmr::component
