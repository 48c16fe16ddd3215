// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/floor_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/kinematics/floor_plane.hpp"
#include "stereowalk/kinematics/humanoid_model.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/robot/robot.hpp"
#include "stereowalk/scene/noise.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::eval {

std::vector<PointTruth> label_points(const scene::World& world, const scene::CameraRig& rig,
                                     std::span<const geometry::CameraPoint> points) {
  const scene::RayCaster caster(world);
  const Eigen::Vector3d origin = rig.world_from_left.translation();
  const Eigen::Isometry3d left_from_world = rig.world_from_left.inverse();
  std::vector<PointTruth> truth;
  truth.reserve(points.size());
  for (const geometry::CameraPoint& p : points) {
    PointTruth t;
    const Eigen::Vector3d ray =
        (rig.world_from_left.linear() * scene::pixel_ray(rig, p.u, p.v)).normalized();
    if (const auto hit = caster.cast(origin, ray)) {
      const bool is_box = hit->kind == scene::SurfaceHit::Kind::Box;
      t.on_floor = !is_box;
      t.box = is_box ? static_cast<int>(hit->index) : -1;
      t.height = hit->point.z();
      t.floor_range = (hit->point - origin).head<2>().norm();
      t.depth = (left_from_world * hit->point).z();
    }
    truth.push_back(t);
  }
  return truth;
}

geometry::Plane3d true_floor(const Eigen::Isometry3d& world_from_camera) {
  return {world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ(),
          world_from_camera.translation().z()};
}

double FloorEvaluation::within(std::size_t band, bool of_extracted) const {
  const std::vector<double>& d = of_extracted ? extracted[band] : kinematics[band];
  if (d.empty()) return 0.0;
  const double limit = kFloorBands[band].limit;
  const auto n = std::count_if(d.begin(), d.end(), [&](double x) { return std::abs(x) <= limit; });
  return static_cast<double>(n) / static_cast<double>(d.size());
}

namespace {

PlaneErrors errors(const geometry::Plane3d& estimate, const geometry::Plane3d& truth) {
  return {geometry::normal_angle(estimate, truth) * 180.0 / std::numbers::pi,
          (estimate.distance - truth.distance) * 1000.0};
}

}  // namespace

FloorEvaluation evaluate_floor(const FloorEvaluationOptions& o) {
  if (o.scenes < 1) throw std::invalid_argument("floor evaluation: scenes must be >= 1");
  if (!(o.calibration_error_rad >= 0))
    throw std::invalid_argument("floor evaluation: calibration error must be >= 0");
  if (o.steps < 0) throw std::invalid_argument("floor evaluation: steps must be >= 0");
  FloorEvaluation result;
  const kinematics::HumanoidModel model;
  for (int s = 0; s < o.scenes; ++s) {
    const std::uint64_t scene_seed = scene::noise::mix(o.seed + static_cast<std::uint64_t>(s));
    const auto random = [&](int k) {
      return scene::noise::to_unit(scene::noise::hash(scene_seed, 17, k));
    };
    // The robot: a few small steps, the head panned and tilted at random, stopped mid-step so
    // the body sways; its joint sensors off by +-calibration_error each.
    robot::RobotSettings settings;
    settings.seed = scene_seed;
    settings.calibration_error_rad = o.calibration_error_rad;
    settings.start_x = -0.1;
    robot::Robot robot(model, settings);
    robot.set_head(-0.3 + 0.6 * random(0), 0.42 + 0.2 * random(1));  // pan +-17, tilt 24..36 deg
    for (int k = 0; k < o.steps; ++k)
      robot.queue_step({0.02 + 0.03 * random(10 + k), -0.01 + 0.02 * random(20 + k),
                        -0.1 + 0.2 * random(30 + k)});
    // The frame is taken somewhere in the last step (standing still without steps).
    const int frames =
        o.steps == 0 ? 1
                     : settings.frames_per_step * (o.steps - 1) + 1 +
                           static_cast<int>(random(2) * (settings.frames_per_step - 1));
    for (int f = 0; f < frames; ++f) robot.advance();

    const scene::World world = scene::make_random_scene(scene_seed);
    const scene::CameraRig rig = robot.camera_rig();
    const scene::RenderedPair pair = scene::render(world, rig, {}, scene_seed);
    const hls::DisparityFrame frame =
        hls::compute_disparity(pair.left, pair.right, hls::EngineParams::defaults());
    geometry::StereoCamera camera = scene::stereo_camera(rig, 0.45, std::numbers::pi / 6);
    camera.camera_height.reset();  // the prior comes from the joints here
    camera.camera_pitch.reset();
    const auto all = geometry::disparity_to_points(frame, camera);
    const auto points = perception::drop_edge_bands(all, camera);

    // The prior: the floor as the measured joint angles put it.
    const kinematics::JointSample& sample = robot.joint_sample();
    const geometry::Plane3d kinematic_floor = kinematics::floor_in_camera(
        kinematics::foot_from_camera(model, sample.angles, sample.support_foot));
    perception::FloorExtractor extractor(camera);
    const perception::FloorEstimate estimate =
        extractor.extract(points, perception::KinematicPrior{kinematic_floor});
    const geometry::Plane3d truth = true_floor(rig.world_from_left);

    SceneResult r;
    r.extracted = errors(estimate.floor, truth);
    r.kinematics = errors(kinematic_floor, truth);
    r.source = perception::floor_source_name(estimate.source);
    r.note = estimate.note;
    r.inlier_fraction = estimate.inlier_fraction;
    r.points = points.size();
    result.scenes.push_back(r);

    const std::vector<PointTruth> labels = label_points(world, rig, points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!labels[i].on_floor) continue;
      const Eigen::Vector3d p = points[i].position.cast<double>();
      for (std::size_t b = 0; b < kFloorBands.size(); ++b)
        if (labels[i].floor_range >= kFloorBands[b].lo &&
            labels[i].floor_range < kFloorBands[b].hi) {
          result.extracted[b].push_back(estimate.floor.height(p));
          result.kinematics[b].push_back(kinematic_floor.height(p));
        }
    }
  }
  return result;
}

}  // namespace stereowalk::eval
