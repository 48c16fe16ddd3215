// SPDX-License-Identifier: Apache-2.0
// A calibration target in the simulated world and the views of it `stereowalk render
// --checkerboard` renders for `stereowalk calibrate`.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::scene {

// The board stands (a thin box, its -x face printed) at kBoardCentre over a carpet floor, its
// face towards world -x; nothing else in the world.
inline const Eigen::Vector3d kBoardCentre{1.0, 0.0, 1.0};
World checkerboard_world(const CalibrationBoard& board);

// The board's inner corners in the world, row by row (rows, then columns along the face).
std::vector<Eigen::Vector3d> checkerboard_corners(const CalibrationBoard& board);

// `count` poses of the rig (its intrinsics and real cameras kept) looking at the board from
// 0.35..0.7 m, up to 35 degrees off its normal, rolled up to +-30 degrees, the board anywhere
// in the image, so that the corners cover the whole image over the set. Every pose keeps the
// whole board (squares and 40% of the border) at least 6 px inside both raw images. The same
// seed gives the same poses.
std::vector<CameraRig> checkerboard_views(const CameraRig& rig, const CalibrationBoard& board,
                                          int count, std::uint64_t seed);

}  // namespace stereowalk::scene
