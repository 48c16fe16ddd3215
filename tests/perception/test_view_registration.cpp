// SPDX-License-Identifier: Apache-2.0
// perception::register_views against the truth: rendered scenes through the engine model, seen
// before and after a step whose slip (a turn and a shift the estimate does not know) is drawn at
// random; the registration must find it.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/perception/view_registration.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"
#include "stereowalk/scene/world.hpp"
#include "../common/test_seed.hpp"

namespace {

using namespace stereowalk;
constexpr double kDeg = std::numbers::pi / 180;

Plane<float> disparity_of(const scene::World& world, const scene::CameraRig& rig,
                          std::uint64_t seed) {
  const scene::RenderedPair pair = scene::render(world, rig, scene::SensorModel{}, seed);
  return hls::disparity_to_float(
      hls::compute_disparity(pair.left, pair.right, hls::EngineParams::defaults()));
}

geometry::StereoCamera camera_of(const scene::CameraRig& rig) {
  geometry::StereoCamera c = scene::stereo_camera(rig, 0.45, std::numbers::pi / 6);
  c.camera_height.reset();
  c.camera_pitch.reset();
  return c;
}

// The slip as a correction of the world: X -> R(yaw) (X - pivot) + pivot + shift.
Eigen::Isometry3d slip(double yaw, const Eigen::Vector2d& shift, const Eigen::Vector2d& pivot) {
  perception::ViewRegistration r;
  r.yaw = yaw;
  r.shift = shift;
  r.pivot = pivot;
  return r.correction();
}

// Twelve random scenes; the camera steps 5 cm forward and turns with the head's pan between the
// views (as on a walk), and the robot slips by up to 0.8 degree and 4 mm about its landed foot.
// Every accepted registration finds the turn within 0.45 degree and their RMS is within 0.17
// degree (a third of the slip's own sigma, 0.5 degree), and at least two thirds of the scenes are
// accepted (the rest see too few depth edges). What limits it is where the engine puts a depth
// edge: the census engine's 9x9 window of 7x7 codes reaches 7 px and fattens the foreground more
// than the 7x7 correlation window before it, and a turn and a sideways shift move those edges
// nearly alike (seeds 20261220 and 1-8: RMS 0.077-0.148 degree, 0.110 on average; without the
// shift's prior 0.101-0.182, 0.142; the correlation engine without it 0.10); 0.17 degree is 0.6 px
// at fx = 200.
TEST(ViewRegistration, FindsTheSlipOfAStepInRandomScenes) {
  const std::uint64_t seed = stereowalk::test::test_seed(20261220);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int accepted = 0;
  double sum_sq = 0;
  constexpr int kScenes = 12;
  for (int i = 0; i < kScenes; ++i) {
    const scene::World world = scene::make_random_scene(seed + i);
    const scene::CameraRig a = scene::make_head_rig(0.45, std::numbers::pi / 6, 0, 0, 0);
    const scene::CameraRig b_estimate =
        scene::make_head_rig(0.45, std::numbers::pi / 6 + 0.02 * unit(rng), 0.05,
                             0.02 * unit(rng), 3 * kDeg * unit(rng));
    const double true_yaw = 0.8 * kDeg * unit(rng);
    const Eigen::Vector2d true_shift(0.004 * unit(rng), 0.004 * unit(rng));
    const Eigen::Vector2d pivot(0.0, 0.04 * unit(rng));  // a foot, under the camera
    scene::CameraRig b_true = b_estimate;
    b_true.world_from_left = slip(true_yaw, true_shift, pivot) * b_estimate.world_from_left;

    const perception::ViewRegistration r = perception::register_views(
        disparity_of(world, a, seed + 100 + i), a.world_from_left,
        disparity_of(world, b_true, seed + 200 + i), b_estimate.world_from_left, camera_of(a),
        pivot);
    const double error = r.yaw - true_yaw;
    std::printf("scene %2d: slip %+.3f deg (%+.1f, %+.1f mm): found %+.3f deg (%+.1f, %+.1f mm), "
                "%d points, peak %.3f px, both ways %.3f deg apart: %s\n",
                i, true_yaw / kDeg, true_shift.x() * 1e3, true_shift.y() * 1e3, r.yaw / kDeg,
                r.shift.x() * 1e3, r.shift.y() * 1e3, r.points, r.peak, r.disagreement / kDeg,
                r.accepted ? "accepted" : "not accepted");
    if (!r.accepted) continue;
    ++accepted;
    sum_sq += error * error;
    EXPECT_LT(std::abs(error), 0.45 * kDeg) << "scene " << i << ", seed " << seed;
  }
  std::printf("seed %llu: %d of %d accepted, RMS %.3f deg\n",
              static_cast<unsigned long long>(seed), accepted, kScenes,
              accepted ? std::sqrt(sum_sq / accepted) / kDeg : 0.0);
  EXPECT_GE(accepted, 2 * kScenes / 3) << "seed " << seed;
  if (accepted > 0) {
    EXPECT_LT(std::sqrt(sum_sq / accepted), 0.17 * kDeg) << "seed " << seed;
  }
}

// Bare floor pins no turn (its disparity is the same whichever way the camera faces): not
// accepted, whatever the turn.
TEST(ViewRegistration, BareFloorIsNotAccepted) {
  const scene::World world;  // a textured floor, nothing on it
  const scene::CameraRig a = scene::make_head_rig();
  scene::CameraRig b = scene::make_head_rig(0.45, std::numbers::pi / 6, 0.05);
  const Eigen::Isometry3d b_estimate = b.world_from_left;
  b.world_from_left = slip(0.5 * kDeg, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()) *
                      b.world_from_left;
  const perception::ViewRegistration r =
      perception::register_views(disparity_of(world, a, 1), a.world_from_left,
                                 disparity_of(world, b, 2), b_estimate, camera_of(a), {0, 0});
  EXPECT_FALSE(r.accepted) << r.points << " points, peak " << r.peak;
}

TEST(ViewRegistration, RefusesWrongSizesAndSettings) {
  const scene::CameraRig rig = scene::make_head_rig();
  const geometry::StereoCamera camera = camera_of(rig);
  const Plane<float> good(camera.image_width, camera.image_height, 10.0f);
  const Plane<float> small(100, 100, 10.0f);
  const Eigen::Isometry3d pose = rig.world_from_left;
  EXPECT_THROW(perception::register_views(small, pose, good, pose, camera, {0, 0}),
               std::invalid_argument);
  EXPECT_THROW(perception::register_views(good, pose, small, pose, camera, {0, 0}),
               std::invalid_argument);
  perception::ViewRegistrationSettings s;
  s.fine_yaw_step = 0;
  EXPECT_THROW(perception::register_views(good, pose, good, pose, camera, {0, 0}, s),
               std::invalid_argument);
  s = {};
  s.max_yaw = -1;
  EXPECT_THROW(perception::register_views(good, pose, good, pose, camera, {0, 0}, s),
               std::invalid_argument);
  s = {};
  s.shift_sigma = 0;
  EXPECT_THROW(perception::register_views(good, pose, good, pose, camera, {0, 0}, s),
               std::invalid_argument);
  s = {};
  s.shift_prior = -0.001;
  EXPECT_THROW(perception::register_views(good, pose, good, pose, camera, {0, 0}, s),
               std::invalid_argument);
  // A flat disparity (one wall, square on) has no edge: nothing to register, no throw.
  const perception::ViewRegistration r =
      perception::register_views(good, pose, good, pose, camera, {0, 0});
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.points, 0);
}

}  // namespace
