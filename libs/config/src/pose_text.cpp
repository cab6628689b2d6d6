#include "wmr/config/pose_text.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wmr::config {

Pose2 parse_pose(std::string_view text) {
  Pose2 p;
  std::stringstream ss{std::string(text)};
  char c1 = 0;
  char c2 = 0;
  std::string rest;
  if (!(ss >> p.x >> c1 >> p.y >> c2 >> p.theta) || c1 != ',' || c2 != ',' || (ss >> rest) ||
      !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    throw std::invalid_argument("pose '" + std::string(text) +
                                "': expected x,y,theta (finite m, m, rad), e.g. -1,-1,0");
  }
  return p;
}

}  // namespace wmr::config
