// Rendered frames with per-pixel ground truth for the floor tests and the floor evaluation:
// the renderer's pair through the bit-accurate engine model, the points the host makes of it, and
// for each point what it truly is (floor, or which box, and its true height).
#pragma once

#include <cstdint>
#include <vector>

#include "stereowalk/geometry/plane.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::test {

struct PointTruth {
  bool on_floor = false;    // the floor or a decal on it
  int box = -1;             // index into World::boxes, or -1
  double height = 0.0;      // true height of the surface point above the floor, metres
  double floor_range = 0.0; // horizontal distance from the camera's foot point, metres
  double depth = 0.0;       // true depth along the optical axis, metres
};

struct FloorFrame {
  geometry::StereoCamera camera;
  geometry::Plane3d true_floor;  // in the left camera's frame
  std::vector<geometry::CameraPoint> points;
  std::vector<PointTruth> truth;  // one per point
};

// Renders `world` from `rig` (its world_from_left may have any pose over the floor), matches on
// the model engine with the registers' defaults and converts VALID pixels to points.
inline FloorFrame make_floor_frame(const scene::World& world, const scene::CameraRig& rig,
                                   std::uint64_t seed, const scene::SensorModel& sensor = {}) {
  FloorFrame f;
  const scene::RenderedPair pair = scene::render(world, rig, sensor, seed);
  const hls::DisparityFrame frame =
      hls::compute_disparity(pair.left, pair.right, hls::EngineParams::defaults());
  f.camera = scene::stereo_camera(rig, rig.world_from_left.translation().z(), 0.0);
  f.camera.camera_height.reset();
  f.camera.camera_pitch.reset();
  // The floor z = 0 in camera coordinates: up is the world's z axis seen from the camera.
  const Eigen::Matrix3d camera_from_world = rig.world_from_left.linear().transpose();
  f.true_floor = {camera_from_world * Eigen::Vector3d::UnitZ(),
                  rig.world_from_left.translation().z()};
  f.points = geometry::disparity_to_points(frame, f.camera);
  const scene::RayCaster caster(world);
  const Eigen::Vector3d origin = rig.world_from_left.translation();
  f.truth.reserve(f.points.size());
  for (const geometry::CameraPoint& p : f.points) {
    PointTruth t;
    const Eigen::Vector3d ray =
        (rig.world_from_left.linear() * scene::pixel_ray(rig, p.u, p.v)).normalized();
    if (const auto hit = caster.cast(origin, ray)) {
      t.on_floor = hit->kind != scene::SurfaceHit::Kind::Box;
      t.box = hit->kind == scene::SurfaceHit::Kind::Box ? static_cast<int>(hit->index) : -1;
      t.height = hit->point.z();
      t.floor_range = (hit->point - origin).head<2>().norm();
      t.depth = (rig.world_from_left.inverse() * hit->point).z();
    }
    f.truth.push_back(t);
  }
  return f;
}

// perception::drop_edge_bands on a frame, keeping its truth aligned with its points.
inline void drop_edge_bands(FloorFrame& f, const perception::EdgeFilterSettings& settings = {}) {
  // The filter keeps the order: find the kept points by pixel.
  const auto kept = perception::drop_edge_bands(f.points, f.camera, settings);
  std::vector<PointTruth> truth;
  truth.reserve(kept.size());
  std::size_t j = 0;
  for (const geometry::CameraPoint& p : kept) {
    while (f.points[j].u != p.u || f.points[j].v != p.v) ++j;
    truth.push_back(f.truth[j]);
  }
  f.points = kept;
  f.truth = std::move(truth);
}

}  // namespace stereowalk::test
