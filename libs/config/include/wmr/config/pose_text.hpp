#pragma once
/// @file A posture on a command line: "x,y,theta" (m, m, rad), as every process takes it
/// (`--initial-pose`).

#include <string_view>

#include "wmr/kinematics/types.hpp"

namespace wmr::config {

/// "x,y,theta" → Pose2. @throws std::invalid_argument naming the text and the format (also for
/// a NaN or an infinity).
Pose2 parse_pose(std::string_view text);

}  // namespace wmr::config
