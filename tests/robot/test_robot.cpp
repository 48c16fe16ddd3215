// SPDX-License-Identifier: Apache-2.0
// The simulated humanoid: its true joint angles against its true poses, the sensors
// (calibration error, noise, delivery over FIFOs), the head's speed limit, step clamping,
// settings checks and determinism from the seed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/kinematics/floor_plane.hpp"
#include "stereowalk/kinematics/frame_sync.hpp"
#include "stereowalk/kinematics/humanoid_model.hpp"
#include "stereowalk/kinematics/planar_pose.hpp"
#include "stereowalk/robot/robot.hpp"

namespace {

using namespace stereowalk::kinematics;
namespace geometry = stereowalk::geometry;
using stereowalk::robot::FrameFate;
using stereowalk::robot::Robot;
using stereowalk::robot::RobotSettings;
using stereowalk::robot::StepCommand;
using stereowalk::robot::StepLimits;
using stereowalk::test::test_seed;

constexpr double kPi = std::numbers::pi;

double pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).norm();
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

StepCommand random_step(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return {0.06 * unit(rng), 0.03 * unit(rng), 0.35 * unit(rng)};
}

TEST(Robot, StartsInTheNominalPosture) {
  const Robot bot;
  const HumanoidModel model;
  EXPECT_EQ(bot.frame_index(), 0u);
  EXPECT_EQ(bot.support_foot(), Foot::kRight);
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_NEAR(bot.true_angles()[j], nominal_standing_posture(model)[j], 1e-12)
        << joint_name(static_cast<Joint>(j));
  // sim/scene's nominal head, to 1 mm.
  const stereowalk::scene::CameraRig rig = bot.camera_rig();
  const stereowalk::scene::CameraRig nominal = stereowalk::scene::make_head_rig(0.45, kPi / 6);
  EXPECT_NEAR(rig.world_from_left.translation().z(), 0.4509, 1e-4);
  EXPECT_LT(rotation_angle(rig.world_from_left.linear(), nominal.world_from_left.linear()), 1e-12);
  EXPECT_EQ(rig.fx, nominal.fx);
  EXPECT_EQ(rig.baseline, nominal.baseline);
}

TEST(Robot, TrueAnglesReproduceTheTruePoses) {
  const std::uint64_t seed = test_seed(551);
  RobotSettings settings;
  settings.seed = seed;
  Robot bot({}, settings);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 80; ++k) bot.queue_step(random_step(rng));
  const HumanoidModel& model = bot.model();
  double worst = 0.0, highest_swing = 0.0;
  int landings = 0;
  Foot support = bot.support_foot();
  while (bot.walking()) {
    if (bot.frame_index() % 20 == 0) {
      const double pan = unit(rng), tilt = 0.5 + 0.4 * unit(rng);
      bot.set_head(pan, tilt);
    }
    bot.advance();
    const JointAngles& q = bot.true_angles();
    const Eigen::Isometry3d world_from_body = bot.world_from_body();
    for (const Foot foot : {Foot::kLeft, Foot::kRight})
      worst = std::max(worst, pose_error(foot_from_body(model, q, foot),
                                         bot.world_from_foot(foot).inverse() * world_from_body));
    worst = std::max(worst, pose_error(bot.world_from_camera(),
                                       world_from_body * body_from_camera(model, q)));
    worst = std::max(worst, pose_error(bot.camera_rig().world_from_left, bot.world_from_camera()));
    // The support foot stands flat on the floor.
    const Eigen::Isometry3d s = bot.world_from_support_foot();
    EXPECT_NEAR(s.translation().z(), 0.0, 1e-12);
    EXPECT_LT((s.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    const Eigen::Isometry3d swing = bot.world_from_foot(other_foot(bot.support_foot()));
    highest_swing = std::max(highest_swing, swing.translation().z());
    EXPECT_LT((swing.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);  // level
    if (bot.support_foot() != support) {
      // A step ended: both feet on the floor, the sample names the new support foot.
      ++landings;
      support = bot.support_foot();
      EXPECT_NEAR(swing.translation().z(), 0.0, 1e-12);
      EXPECT_EQ(bot.joint_sample().support_foot, support);
      EXPECT_EQ(bot.step_phase(), 0.0);
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(landings, 80);
  EXPECT_NEAR(highest_swing, settings.foot_lift, 1e-3);
}

TEST(Robot, StepTakesItsFramesAndAlternatesFeet) {
  RobotSettings settings;
  settings.frames_per_step = 10;
  Robot bot({}, settings);
  bot.queue_step({0.05, 0, 0});
  bot.queue_step({0.05, 0, 0});
  EXPECT_TRUE(bot.walking());
  for (int i = 1; i <= 9; ++i) {
    bot.advance();
    EXPECT_EQ(bot.support_foot(), Foot::kRight) << i;
    EXPECT_NEAR(bot.step_phase(), i / 10.0, 1e-15);
  }
  bot.advance();  // landing frame
  EXPECT_EQ(bot.support_foot(), Foot::kLeft);
  EXPECT_EQ(bot.steps_completed(), 1u);
  for (int i = 0; i < 10; ++i) bot.advance();
  EXPECT_EQ(bot.support_foot(), Foot::kRight);
  EXPECT_FALSE(bot.walking());
}

TEST(Robot, StepsAreClampedToTheLimits) {
  RobotSettings settings;
  settings.slip_sigma_m = 0.0;
  settings.slip_sigma_rad = 0.0;
  Robot bot({}, settings);
  const StepCommand queued = bot.queue_step({1.0, -1.0, 2.0});
  EXPECT_EQ(queued, (StepCommand{0.06, -0.03, 0.35}));
  EXPECT_EQ(bot.queue_step({-0.01, 0.01, -0.1}), (StepCommand{-0.01, 0.01, -0.1}));
  EXPECT_THROW(bot.queue_step({std::nan(""), 0, 0}), std::invalid_argument);
  EXPECT_EQ(bot.queued_steps(), 2u);
  // Without slip the stance centre moves by exactly the queued commands.
  const Eigen::Isometry3d expected = bot.stance_centre() * planar_pose(0.06, -0.03, 0.35) *
                                     planar_pose(-0.01, 0.01, -0.1);
  while (bot.walking()) bot.advance();
  EXPECT_LT(pose_error(bot.stance_centre(), expected), 1e-12);
}

TEST(Robot, ExtremeStepsStayWithinTheLegsReach) {
  // Every corner of the limits, twice in a row and then reversed twice (a repeated step keeps
  // the feet farthest apart, a reversal makes the swing foot travel farthest), with the default
  // sways: no inverse kinematics failure.
  Robot bot;
  const StepLimits limits;
  std::vector<StepCommand> corners;
  for (const double f : {-1.0, 0.0, 1.0})
    for (const double s : {-1.0, 0.0, 1.0})
      for (const double t : {-1.0, 0.0, 1.0})
        corners.push_back({f * limits.max_forward, s * limits.max_sideways, t * limits.max_turn});
  for (const StepCommand& a : corners) {
    const StepCommand reversed{-a.forward, -a.sideways, -a.turn};
    for (const StepCommand& c : {a, a, reversed, reversed}) bot.queue_step(c);
  }
  EXPECT_NO_THROW(while (bot.walking()) bot.advance());
  EXPECT_EQ(bot.steps_completed(), 4 * corners.size());
}

TEST(Robot, SlipMovesTheRobotButNotItsJoints) {
  RobotSettings settings;
  settings.slip_sigma_m = 0.01;
  settings.slip_sigma_rad = 0.02;
  RobotSettings exact = settings;
  exact.slip_sigma_m = 0.0;
  exact.slip_sigma_rad = 0.0;
  Robot slipping({}, settings), planned({}, exact);
  for (Robot* bot : {&slipping, &planned}) {
    bot->queue_step({0.04, 0.0, 0.1});
    while (bot->walking()) bot->advance();
  }
  EXPECT_EQ(slipping.true_angles(), planned.true_angles());
  const double off = (slipping.world_from_body().translation() -
                      planned.world_from_body().translation()).norm();
  EXPECT_GT(off, 1e-4);
  EXPECT_LT(off, 0.06);
}

TEST(Robot, CalibrationErrorShowsInTheMeasuredCameraPose) {
  const std::uint64_t seed = test_seed(552);
  const double error = 2.0 * kPi / 180.0;
  double sum_angle = 0.0, sum_pitch = 0.0;
  const int robots = 10;
  for (int r = 0; r < robots; ++r) {
    RobotSettings settings;
    settings.seed = seed + static_cast<std::uint64_t>(r);
    settings.calibration_error_rad = error;
    settings.joint_noise_rad = 0.0;
    Robot bot({}, settings);
    bot.queue_step({0.03, 0.01, 0.1});
    for (int i = 0; i < 7; ++i) bot.advance();  // mid-step
    const HumanoidModel& model = bot.model();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(std::abs(bot.calibration_offsets()[j]), error);
      EXPECT_EQ(bot.joint_sample().angles[j], bot.true_angles()[j] + bot.calibration_offsets()[j]);
    }
    // What the host computes from the measured angles against the truth.
    const Foot support = bot.support_foot();
    const Eigen::Isometry3d measured = foot_from_camera(model, bot.joint_sample().angles, support);
    const Eigen::Isometry3d truth =
        bot.world_from_support_foot().inverse() * bot.world_from_camera();
    EXPECT_LT(pose_error(foot_from_camera(model, bot.true_angles(), support), truth), 1e-9);
    const double angle = rotation_angle(measured.linear(), truth.linear());
    EXPECT_LE(angle, 8 * error + 1e-9);  // eight joints between the sole and the camera
    sum_angle += angle;
    const geometry::CameraAttitude m = geometry::attitude_over(floor_in_camera(measured));
    const geometry::CameraAttitude t = geometry::attitude_over(floor_in_camera(truth));
    sum_pitch += std::abs(m.pitch - t.pitch);
    EXPECT_LT(std::abs(m.height - t.height), 0.05);
  }
  const double mean_angle_deg = sum_angle / robots * 180.0 / kPi;
  const double mean_pitch_deg = sum_pitch / robots * 180.0 / kPi;
  std::cout << "camera rotation error " << mean_angle_deg << " deg, pitch error "
            << mean_pitch_deg << " deg (mean of " << robots << ")\n";
  EXPECT_GT(mean_angle_deg, 1.0);
  EXPECT_LT(mean_angle_deg, 10.0);
  EXPECT_GT(mean_pitch_deg, 0.5);
  EXPECT_LT(mean_pitch_deg, 8.0);
}

TEST(Robot, JointNoiseHasItsSigma) {
  const std::uint64_t seed = test_seed(553);
  RobotSettings settings;
  settings.seed = seed;
  settings.joint_noise_rad = 0.01;
  Robot bot({}, settings);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int i = 0; i < 500; ++i) {
    bot.advance();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double e = bot.joint_sample().angles[j] - bot.true_angles()[j];
      sum += e;
      sum_sq += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.01 * 5 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.01, 0.0005);
}

TEST(Robot, HeadMovesAtItsMaximumSpeed) {
  RobotSettings settings;
  settings.head_max_speed = 0.05;
  Robot bot({}, settings);
  bot.set_head(1.0, -0.2);  // pan 1.0 away (20 frames), tilt 0.7236 away (15 frames)
  double pan = bot.true_angles()[Joint::kNeckPan], tilt = bot.true_angles()[Joint::kNeckTilt];
  for (int i = 1; i <= 25; ++i) {
    bot.advance();
    const double new_pan = bot.true_angles()[Joint::kNeckPan];
    const double new_tilt = bot.true_angles()[Joint::kNeckTilt];
    EXPECT_LE(std::abs(new_pan - pan), 0.05 + 1e-15);
    EXPECT_LE(std::abs(new_tilt - tilt), 0.05 + 1e-15);
    if (i < 20) {
      EXPECT_LT(new_pan, 1.0 - 1e-9) << i;
    } else {
      EXPECT_DOUBLE_EQ(new_pan, 1.0) << i;
    }
    if (i < 15) {
      EXPECT_GT(new_tilt, -0.2 + 1e-9) << i;
    } else {
      EXPECT_DOUBLE_EQ(new_tilt, -0.2) << i;
    }
    pan = new_pan;
    tilt = new_tilt;
  }
  // Targets beyond the neck's range are clamped to it.
  const HumanoidModel model;
  bot.set_head(3.0, 2.0);
  EXPECT_EQ(bot.head_pan_target(), model.neck_pan_limit);
  EXPECT_EQ(bot.head_tilt_target(), model.neck_tilt_max);
  EXPECT_THROW(bot.set_head(std::nan(""), 0.0), std::invalid_argument);
}

TEST(Robot, DeliveryIsLateJitteredLossyAndInOrder) {
  const std::uint64_t seed = test_seed(554);
  RobotSettings settings;
  settings.seed = seed;
  settings.first_frame_number = 65000;
  settings.joints = {2, 3, 0.1};
  settings.images = {5, 0, 0.2};
  Robot bot({}, settings);
  std::vector<JointSample> joints;
  std::vector<std::uint16_t> images;
  const int frames = 4000;
  for (int i = 0; i < frames; ++i) {
    bot.advance();
    const std::uint64_t now = bot.frame_index();
    for (const JointSample& s : bot.take_delivered_joints()) {
      // Latency 2 + jitter 0..3: the sample is 2 to 5 frames old when it arrives.
      const int age = frame_difference(bot.frame_number(), s.frame_number);
      EXPECT_GE(age, 2);
      EXPECT_LE(age, 5);
      const FrameFate& fate = bot.delivery_log().at(now - static_cast<std::uint64_t>(age));
      EXPECT_FALSE(fate.joints_dropped);
      EXPECT_EQ(fate.joints_arrival, now);
      joints.push_back(s);
    }
    for (const std::uint16_t f : bot.take_delivered_image_frames()) {
      EXPECT_EQ(frame_difference(bot.frame_number(), f), 5);  // no jitter
      images.push_back(f);
    }
  }
  for (std::size_t k = 1; k < joints.size(); ++k)
    EXPECT_GT(frame_difference(joints[k].frame_number, joints[k - 1].frame_number), 0);
  for (std::size_t k = 1; k < images.size(); ++k)
    EXPECT_GT(frame_difference(images[k], images[k - 1]), 0);
  // The log accounts for every delivery; the loss rates are near their settings.
  std::uint64_t joints_dropped = 0, images_dropped = 0, joints_arrived = 0, images_arrived = 0;
  for (const FrameFate& fate : bot.delivery_log()) {
    joints_dropped += fate.joints_dropped;
    images_dropped += fate.image_dropped;
    joints_arrived += !fate.joints_dropped && fate.joints_arrival <= bot.frame_index();
    images_arrived += !fate.image_dropped && fate.image_arrival <= bot.frame_index();
  }
  EXPECT_EQ(bot.delivery_log().size(), static_cast<std::size_t>(frames + 1));
  EXPECT_EQ(joints_arrived, joints.size());
  EXPECT_EQ(images_arrived, images.size());
  EXPECT_NEAR(static_cast<double>(joints_dropped) / (frames + 1), 0.1, 0.02);
  EXPECT_NEAR(static_cast<double>(images_dropped) / (frames + 1), 0.2, 0.03);
}

TEST(Robot, FrameNumbersWrap) {
  RobotSettings settings;
  settings.first_frame_number = 65534;
  Robot bot({}, settings);
  EXPECT_EQ(bot.frame_number(), 65534);
  bot.advance();
  bot.advance();
  EXPECT_EQ(bot.frame_number(), 0);
  EXPECT_EQ(bot.joint_sample().frame_number, 0);
  EXPECT_EQ(bot.frame_index(), 2u);
  EXPECT_DOUBLE_EQ(bot.time(), 2.0 / 30.0);
}

// Everything a run produces, to compare two runs.
struct Trace {
  std::vector<JointSample> samples, delivered_joints;
  std::vector<std::uint16_t> delivered_images;
  std::vector<Eigen::Matrix4d> cameras;
  JointAngles offsets;
};

Trace trace(std::uint64_t seed) {
  RobotSettings settings;
  settings.seed = seed;
  settings.calibration_error_rad = 0.01;
  Robot bot({}, settings);
  std::mt19937_64 rng(7);  // the same commands for every seed
  Trace t;
  t.offsets = bot.calibration_offsets();
  for (int i = 0; i < 600; ++i) {
    if (!bot.walking()) bot.queue_step(random_step(rng));
    if (i % 50 == 0) bot.set_head(0.3 * (i % 3), 0.5);
    bot.advance();
    t.samples.push_back(bot.joint_sample());
    t.cameras.push_back(bot.world_from_camera().matrix());
    for (const JointSample& s : bot.take_delivered_joints()) t.delivered_joints.push_back(s);
    for (const std::uint16_t f : bot.take_delivered_image_frames()) t.delivered_images.push_back(f);
  }
  return t;
}

TEST(Robot, DeterministicFromTheSeed) {
  const std::uint64_t seed = test_seed(555);
  const Trace a = trace(seed), b = trace(seed), c = trace(seed + 1);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.delivered_joints, b.delivered_joints);
  EXPECT_EQ(a.delivered_images, b.delivered_images);
  EXPECT_EQ(a.cameras, b.cameras);
  EXPECT_EQ(a.offsets, b.offsets);
  // Another seed: other slips, noise and losses.
  EXPECT_NE(a.samples, c.samples);
  EXPECT_NE(a.cameras, c.cameras);
  EXPECT_NE(a.delivered_images, c.delivered_images);
}

TEST(Robot, SettingsAreChecked) {
  const auto refused = [](RobotSettings s, const std::string& name) {
    try {
      const Robot bot({}, s);
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  RobotSettings s;
  s.frames_per_step = 0;
  refused(s, "frames_per_step");
  s = {};
  s.slip_sigma_m = -1;
  refused(s, "slip_sigma_m");
  s = {};
  s.images.drop_probability = 1.5;
  refused(s, "images.drop_probability");
  s = {};
  s.joints.latency_frames = -1;
  refused(s, "joints.latency_frames");
  s = {};
  s.head_max_speed = 0;
  refused(s, "head_max_speed");
  s = {};
  s.calibration_error_rad = std::nan("");
  refused(s, "calibration_error_rad");
  HumanoidModel bad;
  bad.shin_length = 0;
  EXPECT_THROW(Robot(bad, {}), std::invalid_argument);
}

}  // namespace
