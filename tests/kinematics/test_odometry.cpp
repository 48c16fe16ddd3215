// SPDX-License-Identifier: Apache-2.0
// Step odometry against the simulated robot's true pose: exact without slip, drifting like a
// random walk with it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/kinematics/odometry.hpp"
#include "stereowalk/kinematics/planar_pose.hpp"
#include "stereowalk/robot/robot.hpp"

namespace {

using namespace stereowalk::kinematics;
using stereowalk::test::test_seed;
namespace robot = stereowalk::robot;

robot::RobotSettings exact_sensors(std::uint64_t seed) {
  robot::RobotSettings s;
  s.seed = seed;
  s.slip_sigma_m = 0.0;
  s.slip_sigma_rad = 0.0;
  s.joint_noise_rad = 0.0;
  s.calibration_error_rad = 0.0;
  s.start_x = 1.0;
  s.start_y = -0.5;
  s.start_yaw = 0.3;
  return s;
}

// A random step within the limits, now and then one beyond them (clamped).
robot::StepCommand random_step(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double scale = std::bernoulli_distribution(0.1)(rng) ? 2.0 : 1.0;
  return {scale * 0.06 * unit(rng), scale * 0.03 * unit(rng), scale * 0.35 * unit(rng)};
}

double yaw_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::remainder(yaw_of(a) - yaw_of(b), 2.0 * std::numbers::pi);
}

TEST(Odometry, ExactWithoutSlip) {
  const std::uint64_t seed = test_seed(541);
  robot::Robot bot({}, exact_sensors(seed));
  Odometry odometry(bot.model(), bot.world_from_support_foot(), bot.support_foot());
  odometry.update(bot.joint_sample());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int steps = 150;
  for (int k = 0; k < steps; ++k) bot.queue_step(random_step(rng));
  double worst = 0.0;
  for (int frame = 1; bot.walking() || frame < 20; ++frame) {
    if (frame % 30 == 0) {
      const double pan = unit(rng), tilt = 0.5 + 0.3 * unit(rng);
      bot.set_head(pan, tilt);
    }
    bot.advance();
    odometry.update(bot.joint_sample());
    ASSERT_EQ(odometry.support_foot(), bot.support_foot());
    worst = std::max(worst, (odometry.world_from_body().matrix() - bot.world_from_body().matrix())
                                .norm());
    worst = std::max(
        worst, (odometry.world_from_camera().matrix() - bot.world_from_camera().matrix()).norm());
    worst = std::max(worst, (odometry.world_from_support_foot().matrix() -
                             bot.world_from_support_foot().matrix())
                                .norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(odometry.steps(), static_cast<std::uint64_t>(steps));
  EXPECT_EQ(bot.steps_completed(), static_cast<std::uint64_t>(steps));
  // It went somewhere.
  EXPECT_GT((bot.world_from_body().translation() - Eigen::Vector3d(1.0, -0.5, 0)).norm(), 0.1);
}

// Walks `steps` random steps feeding every joint sample to odometry; returns the odometry's
// error of the support foot's position and yaw after each step.
struct Drift {
  std::vector<double> position, yaw;
};
Drift walk_with_slip(std::uint64_t seed, int steps, double sigma_m, double sigma_rad) {
  robot::RobotSettings settings = exact_sensors(seed);
  settings.slip_sigma_m = sigma_m;
  settings.slip_sigma_rad = sigma_rad;
  robot::Robot bot({}, settings);
  Odometry odometry(bot.model(), bot.world_from_support_foot(), bot.support_foot());
  std::mt19937_64 rng(seed);
  for (int k = 0; k < steps; ++k) bot.queue_step(random_step(rng));
  Drift drift;
  while (bot.walking()) {
    bot.advance();
    odometry.update(bot.joint_sample());
    if (bot.step_phase() == 0.0 && odometry.steps() > drift.position.size()) {
      drift.position.push_back((odometry.world_from_support_foot().translation() -
                                bot.world_from_support_foot().translation())
                                   .norm());
      drift.yaw.push_back(yaw_error(odometry.world_from_support_foot(),
                                    bot.world_from_support_foot()));
    }
  }
  EXPECT_EQ(drift.position.size(), static_cast<std::size_t>(steps));
  return drift;
}

TEST(Odometry, TranslationalSlipDriftsLikeARandomWalk) {
  const std::uint64_t seed = test_seed(542);
  const double sigma = 0.003;
  const int steps = 200;
  const int robots = 10;
  // Without rotational slip the error after n steps is a sum of n isotropic 2D slips:
  // |error|^2 / (sigma^2 n) ~ chi-squared with 2 degrees of freedom.
  double sum_sq_early = 0.0, sum_sq_late = 0.0;
  for (int r = 0; r < robots; ++r) {
    const Drift drift = walk_with_slip(seed + static_cast<std::uint64_t>(r), steps, sigma, 0.0);
    for (int k = 0; k < steps; ++k) {
      EXPECT_LE(drift.position[k], 5.0 * sigma * std::sqrt(k + 1.0))
          << "robot " << r << " step " << k;
      EXPECT_NEAR(drift.yaw[k], 0.0, 1e-12);
    }
    sum_sq_early += drift.position[19] * drift.position[19];
    sum_sq_late += drift.position[steps - 1] * drift.position[steps - 1];
  }
  const double rms_late = std::sqrt(sum_sq_late / robots);
  const double rms_early = std::sqrt(sum_sq_early / robots);
  // Expected sqrt(2) sigma sqrt(n); the spread of 10 robots stays well within these bounds.
  EXPECT_GT(rms_late, 0.7 * sigma * std::sqrt(steps));
  EXPECT_LT(rms_late, 2.2 * sigma * std::sqrt(steps));
  EXPECT_GT(rms_late, 1.5 * rms_early);  // it grows (sqrt(10) expected)
}

TEST(Odometry, RotationalSlipDriftsTheHeading) {
  const std::uint64_t seed = test_seed(543);
  const double sigma_m = 0.003, sigma_rad = 0.0087;
  const int steps = 200;
  for (int r = 0; r < 5; ++r) {
    const Drift drift =
        walk_with_slip(seed + static_cast<std::uint64_t>(r), steps, sigma_m, sigma_rad);
    // The heading error is the sum of the yaw slips: N(0, sigma^2 n).
    for (int k = 0; k < steps; ++k)
      EXPECT_LE(std::abs(drift.yaw[k]), 5.0 * sigma_rad * std::sqrt(k + 1.0))
          << "robot " << r << " step " << k;
    EXPECT_GT(std::abs(drift.yaw[steps - 1]) + drift.position[steps - 1], 0.0);
    // The position error also grows with the heading error times the distance walked
    // (at most 0.06 m a step): a loose bound.
    EXPECT_LE(drift.position[steps - 1],
              5.0 * sigma_m * std::sqrt(steps) + 5.0 * sigma_rad * std::sqrt(steps) * 0.06 * steps);
  }
}

TEST(Odometry, StartsOnTheFloor) {
  const HumanoidModel model;
  Eigen::Isometry3d tilted = planar_pose(0.5, 0.2, 1.0);
  tilted.translation().z() = 0.3;
  tilted.rotate(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Odometry odometry(model, tilted, Foot::kLeft);
  EXPECT_LT((odometry.world_from_support_foot().matrix() - planar_pose(0.5, 0.2, 1.0).matrix())
                .norm(),
            1e-12);
  EXPECT_EQ(odometry.steps(), 0u);
  // Before any sample, the nominal posture: the body straight above the support foot's hip.
  EXPECT_NEAR(odometry.world_from_body().translation().z(), nominal_body_height(model), 1e-12);
}

}  // namespace
