// SPDX-License-Identifier: Apache-2.0
// Forward kinematics against poses computed by hand from the model's link lengths, the camera's
// optical axes, the nominal posture's camera height and pitch, and the leg inverse kinematics
// as the inverse of the forward kinematics.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/kinematics/floor_plane.hpp"
#include "stereowalk/kinematics/humanoid_model.hpp"

namespace {

using namespace stereowalk::kinematics;
namespace geometry = stereowalk::geometry;
using stereowalk::test::test_seed;

constexpr double kPi = std::numbers::pi;

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  EXPECT_LT((actual - expected).norm(), tol) << "actual " << actual.transpose() << ", expected "
                                             << expected.transpose();
}

void expect_rotation_near(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& expected,
                          double tol) {
  EXPECT_LT((actual - expected).norm(), tol) << "actual\n" << actual << "\nexpected\n" << expected;
}

TEST(ForwardKinematics, StraightLegsPutTheSolesUnderTheHips) {
  const HumanoidModel m;
  const JointAngles zero;
  const double leg = m.hip_offset_z + m.thigh_length + m.shin_length + m.ankle_height;  // 0.29
  EXPECT_DOUBLE_EQ(leg, 0.29);
  for (const Foot foot : {Foot::kLeft, Foot::kRight}) {
    const double side = foot == Foot::kLeft ? 1.0 : -1.0;
    const Eigen::Isometry3d f = foot_from_body(m, zero, foot);
    expect_near(f.translation(), {0.0, -side * 0.045, 0.29}, 1e-15);
    expect_rotation_near(f.linear(), Eigen::Matrix3d::Identity(), 1e-15);
    const Eigen::Isometry3d b = body_from_foot(m, zero, foot);
    expect_near(b.translation(), {0.0, side * 0.045, -0.29}, 1e-15);
  }
}

TEST(ForwardKinematics, BentKneeSwingsTheShinBackwards) {
  const HumanoidModel m;
  for (const double knee : {kPi / 2, 0.6}) {
    JointAngles angles;
    angles[Joint::kLeftKnee] = knee;
    // Hip (0, 0.045, -0.04), knee 0.11 below it, then shin and ankle height (0.14 together)
    // along (-sin q, 0, -cos q); the sole turned by q about y.
    const Eigen::Isometry3d b = body_from_foot(m, angles, Foot::kLeft);
    expect_near(b.translation(),
                {-0.14 * std::sin(knee), 0.045, -0.04 - 0.11 - 0.14 * std::cos(knee)}, 1e-15);
    expect_rotation_near(b.linear(),
                         Eigen::AngleAxisd(knee, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                         1e-15);
    // The right leg is untouched.
    expect_near(body_from_foot(m, angles, Foot::kRight).translation(), {0, -0.045, -0.29}, 1e-15);
  }
  // At 90 degrees: the sole 0.14 m behind the knee at the knee's height, its x axis down.
  JointAngles right_angle;
  right_angle[Joint::kLeftKnee] = kPi / 2;
  const Eigen::Isometry3d b = body_from_foot(m, right_angle, Foot::kLeft);
  expect_near(b.translation(), {-0.14, 0.045, -0.15}, 1e-15);
  expect_near(b.linear().col(0), {0, 0, -1}, 1e-15);
}

TEST(ForwardKinematics, HipYawTurnsTheFootInPlace) {
  const HumanoidModel m;
  JointAngles angles;
  angles[Joint::kRightHipYaw] = 0.4;
  const Eigen::Isometry3d b = body_from_foot(m, angles, Foot::kRight);
  expect_near(b.translation(), {0, -0.045, -0.29}, 1e-15);
  expect_rotation_near(b.linear(),
                       Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-15);
}

TEST(ForwardKinematics, HipRollSwingsTheLegSideways) {
  const HumanoidModel m;
  JointAngles angles;
  angles[Joint::kLeftHipRoll] = 0.3;  // y towards z: the leg (along -z) swings towards +y
  const Eigen::Isometry3d b = body_from_foot(m, angles, Foot::kLeft);
  const double below = 0.25;  // hip to sole
  expect_near(b.translation(), {0, 0.045 + below * std::sin(0.3), -0.04 - below * std::cos(0.3)},
              1e-15);
}

TEST(ForwardKinematics, CameraOpticalAxesInTheZeroPosture) {
  const HumanoidModel m;
  const Eigen::Isometry3d c = body_from_camera(m, JointAngles{});
  expect_near(c.translation(), {0.035, 0.025, 0.205}, 1e-15);
  expect_near(c.linear().col(0), {0, -1, 0}, 1e-15);  // optical x: right = body -y
  expect_near(c.linear().col(1), {0, 0, -1}, 1e-15);  // optical y: down
  expect_near(c.linear().col(2), {1, 0, 0}, 1e-15);   // optical z: forward
  EXPECT_NEAR(c.linear().determinant(), 1.0, 1e-15);
}

TEST(ForwardKinematics, NeckPanLooksLeft) {
  const HumanoidModel m;
  JointAngles angles;
  angles[Joint::kNeckPan] = kPi / 2;
  const Eigen::Isometry3d c = body_from_camera(m, angles);
  // The camera offset (0.035, 0.025, 0.045) turned by 90 degrees about z: (-0.025, 0.035, 0.045).
  expect_near(c.translation(), {-0.025, 0.035, 0.205}, 1e-15);
  expect_near(c.linear().col(2), {0, 1, 0}, 1e-15);   // looking left
  expect_near(c.linear().col(0), {1, 0, 0}, 1e-15);   // its right is the body's front
  expect_near(c.linear().col(1), {0, 0, -1}, 1e-15);
}

TEST(ForwardKinematics, NeckTiltLooksDown) {
  const HumanoidModel m;
  JointAngles angles;
  angles[Joint::kNeckTilt] = kPi / 2;
  const Eigen::Isometry3d c = body_from_camera(m, angles);
  // Turned by 90 degrees about y: (x, y, z) -> (z, y, -x).
  expect_near(c.translation(), {0.045, 0.025, 0.125}, 1e-15);
  expect_near(c.linear().col(2), {0, 0, -1}, 1e-15);  // straight down
  expect_near(c.linear().col(1), {-1, 0, 0}, 1e-15);  // image down = backwards
}

TEST(ForwardKinematics, NominalPostureCameraHeightAndPitch) {
  const HumanoidModel m;
  const JointAngles nominal = nominal_standing_posture(m, 0.0, kPi / 6);
  // Thigh and shin at 25 degrees from the vertical; the head's offset tilted by 30 degrees.
  const double body = 0.04 + 0.22 * std::cos(kPi * 25 / 180) + 0.03;
  EXPECT_NEAR(nominal_body_height(m), body, 1e-15);
  const double camera = body + 0.16 - 0.035 * std::sin(kPi / 6) + 0.045 * std::cos(kPi / 6);
  EXPECT_NEAR(camera, 0.4509, 5e-5);
  for (const Foot foot : {Foot::kLeft, Foot::kRight}) {
    const Eigen::Isometry3d f = foot_from_camera(m, nominal, foot);
    EXPECT_NEAR(f.translation().z(), camera, 1e-14);
    const geometry::CameraAttitude attitude = geometry::attitude_over(floor_in_camera(f));
    EXPECT_NEAR(attitude.height, camera, 1e-14);
    EXPECT_NEAR(std::abs(attitude.height - 0.45), 0.0, 0.002);
    EXPECT_NEAR(attitude.pitch, kPi / 6, 1e-14);
    EXPECT_NEAR(attitude.roll, 0.0, 1e-14);
    // Body level, feet flat under the hips.
    const Eigen::Isometry3d fb = foot_from_body(m, nominal, foot);
    expect_rotation_near(fb.linear(), Eigen::Matrix3d::Identity(), 1e-15);
    EXPECT_NEAR(fb.translation().x(), 0.0, 1e-15);
  }
  // Panning does not change the height or pitch.
  const geometry::CameraAttitude panned = geometry::attitude_over(
      floor_in_camera(foot_from_camera(m, nominal_standing_posture(m, 0.7, kPi / 6), Foot::kLeft)));
  EXPECT_NEAR(panned.height, camera, 1e-14);
  EXPECT_NEAR(panned.pitch, kPi / 6, 1e-14);
}

TEST(InverseKinematics, RecoversRandomLegAngles) {
  const HumanoidModel m;
  std::mt19937_64 rng(test_seed(501));
  std::uniform_real_distribution<double> yaw(-0.6, 0.6), roll(-0.4, 0.4), hip_pitch(-1.0, 0.6),
      knee(0.05, 1.6), ankle_pitch(-0.8, 0.3), ankle_roll(-0.4, 0.4);
  for (int i = 0; i < 2000; ++i) {
    const Foot foot = i % 2 == 0 ? Foot::kLeft : Foot::kRight;
    const LegAngles q{yaw(rng), roll(rng), hip_pitch(rng), knee(rng), ankle_pitch(rng),
                      ankle_roll(rng)};
    JointAngles angles;
    angles.set_leg(foot, q);
    const Eigen::Isometry3d target = body_from_foot(m, angles, foot);
    const auto solved = leg_inverse_kinematics(m, foot, target);
    ASSERT_TRUE(solved.has_value()) << "sample " << i;
    for (std::size_t j = 0; j < kLegJointCount; ++j)
      EXPECT_NEAR((*solved)[j], q[j], 1e-9) << "sample " << i << " joint " << j;
    JointAngles back;
    back.set_leg(foot, *solved);
    const Eigen::Isometry3d reproduced = body_from_foot(m, back, foot);
    EXPECT_LT((reproduced.matrix() - target.matrix()).norm(), 1e-12) << "sample " << i;
  }
}

TEST(InverseKinematics, RefusesUnreachableTargets) {
  const HumanoidModel m;
  Eigen::Isometry3d too_far = Eigen::Isometry3d::Identity();
  too_far.translation() = Eigen::Vector3d(0.0, 0.045, -0.4);  // hip to ankle 0.33 > 0.22
  EXPECT_FALSE(leg_inverse_kinematics(m, Foot::kLeft, too_far).has_value());
  Eigen::Isometry3d above = Eigen::Isometry3d::Identity();
  above.translation() = Eigen::Vector3d(0.0, 0.045, 0.05);  // the ankle above the hip
  EXPECT_FALSE(leg_inverse_kinematics(m, Foot::kLeft, above).has_value());
}

TEST(HumanoidModel, JointsAndNames) {
  EXPECT_EQ(leg_joint(Foot::kLeft, LegJoint::kHipYaw), Joint::kLeftHipYaw);
  EXPECT_EQ(leg_joint(Foot::kRight, LegJoint::kAnkleRoll), Joint::kRightAnkleRoll);
  EXPECT_EQ(static_cast<std::size_t>(Joint::kNeckTilt) + 1, kJointCount);
  EXPECT_EQ(joint_name(Joint::kLeftKnee), "left_knee");
  EXPECT_EQ(joint_name(Joint::kNeckPan), "neck_pan");
  EXPECT_EQ(other_foot(Foot::kLeft), Foot::kRight);
  JointAngles a;
  a[Joint::kRightKnee] = 0.5;
  EXPECT_EQ(a.leg(Foot::kRight)[static_cast<std::size_t>(LegJoint::kKnee)], 0.5);
  EXPECT_EQ(a.leg(Foot::kLeft)[static_cast<std::size_t>(LegJoint::kKnee)], 0.0);
}

TEST(HumanoidModel, ValidateNamesTheBadMember) {
  HumanoidModel m;
  EXPECT_NO_THROW(m.validate());
  m.thigh_length = -0.1;
  try {
    m.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thigh_length"), std::string::npos) << e.what();
  }
  HumanoidModel tilt;
  tilt.neck_tilt_min = 2.0;
  EXPECT_THROW(tilt.validate(), std::invalid_argument);
}

}  // namespace
