// SPDX-License-Identifier: Apache-2.0
// The floor extraction against ground truth, as the paper's figure 7 measures it: the simulated
// robot stands (and sways) in random scenes with its joint sensors miscalibrated; each frame is
// rendered from its true camera pose, matched by the engine model, and the floor extracted with
// the kinematic prior its measured joint angles give. Every true floor pixel's distance from the
// extracted plane (and from the kinematics-only plane) is collected by its range from the robot.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stereowalk/geometry/plane.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::eval {

// What a reconstructed point truly is.
struct PointTruth {
  bool on_floor = false;     // the floor or a decal on it
  int box = -1;              // index into World::boxes, or -1
  double height = 0.0;       // of the true surface point above the floor, metres
  double floor_range = 0.0;  // horizontal distance from the camera's foot point, metres
  double depth = 0.0;        // along the optical axis, metres
};

// Casts each point's pixel ray into the world from the true camera (rig.world_from_left).
std::vector<PointTruth> label_points(const scene::World& world, const scene::CameraRig& rig,
                                     std::span<const geometry::CameraPoint> points);

// The floor z = 0 of the world in the frame of a camera at world_from_camera.
geometry::Plane3d true_floor(const Eigen::Isometry3d& world_from_camera);

struct FloorEvaluationOptions {
  int scenes = 20;
  std::uint64_t seed = 1;
  double calibration_error_rad = 0.0349;  // each joint sensor off by +- this (2 degrees)
  int steps = 3;                          // random steps walked before each frame is taken
};

// The figure-7 ranges, metres from the robot, and the goal within each (95% of floor pixels).
struct RangeBand {
  double lo, hi, limit;
  const char* name;
};
inline constexpr std::array<RangeBand, 4> kFloorBands = {{{0.3, 0.5, 0.010, "0.3-0.5 m"},
                                                          {0.5, 1.0, 0.020, "0.5-1 m"},
                                                          {1.0, 2.0, 0.030, "1-2 m"},
                                                          {2.0, 3.0, 0.030, "2-3 m"}}};

struct PlaneErrors {
  double normal_deg = 0;  // angle to the true floor's normal
  double height_mm = 0;   // camera height error, signed
};

struct SceneResult {
  PlaneErrors extracted, kinematics;
  std::string source;  // perception::floor_source_name
  std::string note;    // perception::FloorEstimate::note
  double inlier_fraction = 0;
  std::size_t points = 0;
};

struct FloorEvaluation {
  std::vector<SceneResult> scenes;
  // Per band: signed distance (metres) of every true floor pixel from the extracted plane and
  // from the kinematics-only plane.
  std::array<std::vector<double>, kFloorBands.size()> extracted, kinematics;
  // Fraction within the band's limit.
  double within(std::size_t band, bool of_extracted) const;
};

// Deterministic from the options. Throws std::invalid_argument for scenes < 1 or a negative
// calibration error.
FloorEvaluation evaluate_floor(const FloorEvaluationOptions& options);

}  // namespace stereowalk::eval
