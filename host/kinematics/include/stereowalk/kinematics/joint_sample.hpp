// SPDX-License-Identifier: Apache-2.0
// One reading of the joint sensors, stamped with the number of the video frame it was taken in
// (the paper's Kinematics module: "all input is time-stamped by a frame number").
#pragma once

#include <cstdint>

#include "stereowalk/kinematics/humanoid_model.hpp"

namespace stereowalk::kinematics {

struct JointSample {
  std::uint16_t frame_number = 0;  // 16 bits, wraps at 65536 like the video header's
  JointAngles angles;              // radians, as measured
  Foot support_foot = Foot::kRight;

  bool operator==(const JointSample&) const = default;
};

}  // namespace stereowalk::kinematics
