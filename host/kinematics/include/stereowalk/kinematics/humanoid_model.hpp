// SPDX-License-Identifier: Apache-2.0
// The humanoid's kinematic description and its forward and (leg) inverse kinematics: the single
// source of the link geometry, used by the host (the Kinematics module: fTb, cTb, odometry) and
// by the simulator (sim/robot), so both agree on what a set of joint angles means.
//
// Frames (all right-handed):
//   body       the body centre (pelvis), x forward, y left, z up;
//   foot sole  one per foot, origin on the sole under the ankle joints, x forward, y left, z up:
//              the sole is its z = 0 plane, so a foot flat on the floor has the floor as z = 0;
//   camera     the left camera's optical frame, x right, y down, z forward (as host/geometry and
//              sim/scene use it).
//
// The chains, from the body (every joint angle 0: legs straight down, head looking forward):
//   leg   translate (0, +-hip_offset_y, -hip_offset_z) (+ for the left leg)
//         -> hip yaw (about z) -> hip roll (about x) -> hip pitch (about y)
//         -> translate (0, 0, -thigh_length) -> knee pitch (about y)
//         -> translate (0, 0, -shin_length) -> ankle pitch (about y) -> ankle roll (about x)
//         -> translate (0, 0, -ankle_height) = the foot sole frame.
//   head  translate neck_position -> neck pan (about z) -> neck tilt (about y)
//         -> translate left_camera_position -> rotate body axes to optical axes = the camera.
// Every joint turns by the right-hand rule about its axis, the same for both legs: a positive
// pitch turns x towards -z (the head looks down; a positive knee angle folds the shin backwards,
// which is how knees bend), a positive roll turns y towards z, a positive yaw (pan) turns x
// towards y (looks left).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string_view>

#include <Eigen/Geometry>

namespace stereowalk::kinematics {

enum class Foot : std::uint8_t { kLeft, kRight };
constexpr Foot other_foot(Foot foot) { return foot == Foot::kLeft ? Foot::kRight : Foot::kLeft; }
std::string_view foot_name(Foot foot);

// The joints of one leg, hip to ankle.
enum class LegJoint : std::uint8_t { kHipYaw, kHipRoll, kHipPitch, kKnee, kAnklePitch, kAnkleRoll };
inline constexpr std::size_t kLegJointCount = 6;

// Every joint: the left leg's six, the right leg's six (in LegJoint order), then the neck.
enum class Joint : std::uint8_t {
  kLeftHipYaw, kLeftHipRoll, kLeftHipPitch, kLeftKnee, kLeftAnklePitch, kLeftAnkleRoll,
  kRightHipYaw, kRightHipRoll, kRightHipPitch, kRightKnee, kRightAnklePitch, kRightAnkleRoll,
  kNeckPan, kNeckTilt,
};
inline constexpr std::size_t kJointCount = 14;
std::string_view joint_name(Joint joint);  // e.g. "left_knee", "neck_tilt"

constexpr Joint leg_joint(Foot foot, LegJoint joint) {
  return static_cast<Joint>((foot == Foot::kLeft ? 0 : kLegJointCount) +
                            static_cast<std::size_t>(joint));
}

// One leg's angles in LegJoint order.
using LegAngles = std::array<double, kLegJointCount>;

// Radians, one per Joint; value-initialized to 0 (the straight posture).
struct JointAngles {
  std::array<double, kJointCount> values{};

  double& operator[](Joint joint) { return values[static_cast<std::size_t>(joint)]; }
  double operator[](Joint joint) const { return values[static_cast<std::size_t>(joint)]; }
  double& operator[](std::size_t index) { return values[index]; }
  double operator[](std::size_t index) const { return values[index]; }

  LegAngles leg(Foot foot) const;
  void set_leg(Foot foot, const LegAngles& leg);

  bool operator==(const JointAngles&) const = default;
};

// A small humanoid after QRIO (about 0.5 m tall). Lengths in metres, angles in radians. The
// defaults put the left camera 0.4509 m above the floor in the nominal standing posture with
// the head tilted 30 degrees down (sim/scene's nominal head: 0.45 m, 30 degrees).
struct HumanoidModel {
  double hip_offset_y = 0.045;  // body centre to each hip joint, sideways
  double hip_offset_z = 0.04;   // body centre down to the hip joints
  double thigh_length = 0.11;   // hip joints to knee
  double shin_length = 0.11;    // knee to ankle joints
  double ankle_height = 0.03;   // ankle joints down to the sole
  // Body centre to the neck joints (pan and tilt axes meet there).
  Eigen::Vector3d neck_position{0.0, 0.0, 0.16};
  // Neck joints to the left camera's optical centre, in the head's axes (x forward, y left,
  // z up): the head's stereo pair straddles the neck, 5 cm baseline.
  Eigen::Vector3d left_camera_position{0.035, 0.025, 0.045};
  // The nominal standing posture: knees bent this much, hips and ankles half of it back, so
  // body and feet stay parallel (see nominal_standing_posture).
  double nominal_knee_bend = 50.0 * std::numbers::pi / 180.0;
  // Head joint ranges.
  double neck_pan_limit = 100.0 * std::numbers::pi / 180.0;  // |pan| at most
  double neck_tilt_min = -20.0 * std::numbers::pi / 180.0;   // looking up
  double neck_tilt_max = 70.0 * std::numbers::pi / 180.0;    // looking down

  // Throws std::invalid_argument naming the first member that is not finite, not positive
  // (lengths, knee bend) or out of order (tilt range).
  void validate() const;
};

// Standing on both feet, body level above them, feet under the hips: hip pitch -k/2, knee k,
// ankle pitch -k/2 (k = model.nominal_knee_bend), every yaw and roll 0, and the given head.
// With the default model and neck_tilt = pi/6 the left camera's optical centre is 0.4509 m above
// the floor and its optical axis 30 degrees below the horizontal.
JointAngles nominal_standing_posture(const HumanoidModel& model, double neck_pan = 0.0,
                                     double neck_tilt = std::numbers::pi / 6.0);

// Height of the body centre above the soles in the nominal standing posture.
double nominal_body_height(const HumanoidModel& model);

// The foot sole frame in the body frame (body_from_foot) and its inverse, the body centre's
// pose in the foot sole frame: the paper's fTb.
Eigen::Isometry3d body_from_foot(const HumanoidModel& model, const JointAngles& angles, Foot foot);
Eigen::Isometry3d foot_from_body(const HumanoidModel& model, const JointAngles& angles, Foot foot);

// The left camera's optical frame in the body frame: the paper's cTb (as body_from_camera).
Eigen::Isometry3d body_from_camera(const HumanoidModel& model, const JointAngles& angles);

// foot_from_body * body_from_camera: the camera in the sole frame of `foot`.
Eigen::Isometry3d foot_from_camera(const HumanoidModel& model, const JointAngles& angles,
                                   Foot foot);

// The leg's joint angles that put the sole of `foot` at `target` (body_from_foot), analytic, or
// nullopt when the ankle is out of reach (farther from the hip than thigh + shin, or closer than
// their difference) or the hip is not above the ankle in the sole's axes. Of the solutions the
// one with knee >= 0 (bent forward), |hip roll| <= pi/2 and |ankle roll| < pi/2 is returned:
// forward kinematics of the result reproduces the target to rounding, and angles that satisfy
// those bounds (and keep the hip above the ankle) are recovered.
std::optional<LegAngles> leg_inverse_kinematics(const HumanoidModel& model, Foot foot,
                                                const Eigen::Isometry3d& target);

}  // namespace stereowalk::kinematics
