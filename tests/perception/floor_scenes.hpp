// SPDX-License-Identifier: Apache-2.0
// Rendered frames with per-pixel ground truth for the floor tests: the renderer's pair through the
// bit-accurate engine model, the points the host makes of it (edge bands dropped, as the host
// does), and for each point what it truly is (eval::label_points).
#pragma once

#include <cstdint>
#include <vector>

#include "stereowalk/eval/floor_evaluation.hpp"
#include "stereowalk/geometry/plane.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::test {

struct FloorFrame {
  geometry::StereoCamera camera;
  geometry::Plane3d true_floor;  // in the left camera's frame
  std::vector<geometry::CameraPoint> points;
  std::vector<eval::PointTruth> truth;  // one per point
};

// Renders `world` from `rig`, matches on the model engine with the registers' defaults and
// converts VALID pixels to points, without those along depth edges.
inline FloorFrame make_floor_frame(const scene::World& world, const scene::CameraRig& rig,
                                   std::uint64_t seed, const scene::SensorModel& sensor = {}) {
  FloorFrame f;
  const scene::RenderedPair pair = scene::render(world, rig, sensor, seed);
  const hls::DisparityFrame frame =
      hls::compute_disparity(pair.left, pair.right, hls::EngineParams::defaults());
  f.camera = scene::stereo_camera(rig, rig.world_from_left.translation().z(), 0.0);
  f.camera.camera_height.reset();
  f.camera.camera_pitch.reset();
  f.true_floor = eval::true_floor(rig.world_from_left);
  f.points = perception::drop_edge_bands(geometry::disparity_to_points(frame, f.camera), f.camera);
  f.truth = eval::label_points(world, rig, f.points);
  return f;
}

}  // namespace stereowalk::test
