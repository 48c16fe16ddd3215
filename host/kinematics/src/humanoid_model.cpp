// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/kinematics/humanoid_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace stereowalk::kinematics {

namespace {

Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rot_z(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Body axes (x forward, y left, z up) to optical axes (x right, y down, z forward): the columns
// are the optical axes in body coordinates.
Eigen::Matrix3d body_from_optical_rotation() {
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitY();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  return r;
}

Eigen::Vector3d hip_position(const HumanoidModel& model, Foot foot) {
  const double side = foot == Foot::kLeft ? 1.0 : -1.0;
  return {0.0, side * model.hip_offset_y, -model.hip_offset_z};
}

void require(bool ok, const char* member, const char* problem) {
  if (!ok) throw std::invalid_argument(std::string("HumanoidModel.") + member + ": " + problem);
}

}  // namespace

std::string_view foot_name(Foot foot) { return foot == Foot::kLeft ? "left" : "right"; }

std::string_view joint_name(Joint joint) {
  static constexpr std::array<std::string_view, kJointCount> kNames = {
      "left_hip_yaw",   "left_hip_roll",   "left_hip_pitch",   "left_knee",
      "left_ankle_pitch", "left_ankle_roll", "right_hip_yaw",  "right_hip_roll",
      "right_hip_pitch", "right_knee",     "right_ankle_pitch", "right_ankle_roll",
      "neck_pan",       "neck_tilt"};
  return kNames.at(static_cast<std::size_t>(joint));
}

LegAngles JointAngles::leg(Foot foot) const {
  LegAngles leg{};
  for (std::size_t j = 0; j < kLegJointCount; ++j)
    leg[j] = (*this)[leg_joint(foot, static_cast<LegJoint>(j))];
  return leg;
}

void JointAngles::set_leg(Foot foot, const LegAngles& leg) {
  for (std::size_t j = 0; j < kLegJointCount; ++j)
    (*this)[leg_joint(foot, static_cast<LegJoint>(j))] = leg[j];
}

void HumanoidModel::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(positive(hip_offset_y), "hip_offset_y", "must be positive and finite");
  require(std::isfinite(hip_offset_z), "hip_offset_z", "must be finite");
  require(positive(thigh_length), "thigh_length", "must be positive and finite");
  require(positive(shin_length), "shin_length", "must be positive and finite");
  require(std::isfinite(ankle_height) && ankle_height >= 0, "ankle_height",
          "must be finite and >= 0");
  require(neck_position.allFinite(), "neck_position", "must be finite");
  require(left_camera_position.allFinite(), "left_camera_position", "must be finite");
  require(positive(nominal_knee_bend) && nominal_knee_bend < std::numbers::pi, "nominal_knee_bend",
          "must be in (0, pi)");
  require(positive(neck_pan_limit), "neck_pan_limit", "must be positive and finite");
  require(std::isfinite(neck_tilt_min) && std::isfinite(neck_tilt_max) &&
              neck_tilt_min < neck_tilt_max,
          "neck_tilt_min", "must be finite and below neck_tilt_max");
}

JointAngles nominal_standing_posture(const HumanoidModel& model, double neck_pan,
                                     double neck_tilt) {
  JointAngles angles;
  const double half = 0.5 * model.nominal_knee_bend;
  for (const Foot foot : {Foot::kLeft, Foot::kRight}) {
    angles[leg_joint(foot, LegJoint::kHipPitch)] = -half;
    angles[leg_joint(foot, LegJoint::kKnee)] = model.nominal_knee_bend;
    angles[leg_joint(foot, LegJoint::kAnklePitch)] = -half;
  }
  angles[Joint::kNeckPan] = neck_pan;
  angles[Joint::kNeckTilt] = neck_tilt;
  return angles;
}

double nominal_body_height(const HumanoidModel& model) {
  // Thigh and shin both lean by half the knee bend from the vertical.
  return model.hip_offset_z + (model.thigh_length + model.shin_length) *
                                  std::cos(0.5 * model.nominal_knee_bend) +
         model.ankle_height;
}

Eigen::Isometry3d body_from_foot(const HumanoidModel& model, const JointAngles& angles,
                                 Foot foot) {
  const LegAngles q = angles.leg(foot);
  const auto at = [&q](LegJoint j) { return q[static_cast<std::size_t>(j)]; };
  const Eigen::Matrix3d hip = rot_z(at(LegJoint::kHipYaw)) * rot_x(at(LegJoint::kHipRoll)) *
                              rot_y(at(LegJoint::kHipPitch));
  const Eigen::Matrix3d shin = hip * rot_y(at(LegJoint::kKnee));
  const Eigen::Matrix3d sole =
      shin * rot_y(at(LegJoint::kAnklePitch)) * rot_x(at(LegJoint::kAnkleRoll));
  const Eigen::Vector3d ankle = hip_position(model, foot) +
                                hip * Eigen::Vector3d(0, 0, -model.thigh_length) +
                                shin * Eigen::Vector3d(0, 0, -model.shin_length);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = sole;
  pose.translation() = ankle + sole * Eigen::Vector3d(0, 0, -model.ankle_height);
  return pose;
}

Eigen::Isometry3d foot_from_body(const HumanoidModel& model, const JointAngles& angles,
                                 Foot foot) {
  return body_from_foot(model, angles, foot).inverse();
}

Eigen::Isometry3d body_from_camera(const HumanoidModel& model, const JointAngles& angles) {
  const Eigen::Matrix3d head = rot_z(angles[Joint::kNeckPan]) * rot_y(angles[Joint::kNeckTilt]);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = head * body_from_optical_rotation();
  pose.translation() = model.neck_position + head * model.left_camera_position;
  return pose;
}

Eigen::Isometry3d foot_from_camera(const HumanoidModel& model, const JointAngles& angles,
                                   Foot foot) {
  return foot_from_body(model, angles, foot) * body_from_camera(model, angles);
}

std::optional<LegAngles> leg_inverse_kinematics(const HumanoidModel& model, Foot foot,
                                                const Eigen::Isometry3d& target) {
  const double l1 = model.thigh_length;
  const double l2 = model.shin_length;
  const Eigen::Matrix3d sole = target.linear();
  const Eigen::Vector3d ankle =
      target.translation() + sole * Eigen::Vector3d(0, 0, model.ankle_height);
  // The hip as seen from the ankle in the sole's axes: (u, w sin(ankle roll), w cos(ankle roll))
  // with u = -l1 sin(knee + ankle pitch) - l2 sin(ankle pitch),
  //      w =  l1 cos(knee + ankle pitch) + l2 cos(ankle pitch).
  const Eigen::Vector3d r = sole.transpose() * (hip_position(model, foot) - ankle);
  const double reach = r.norm();
  const double cos_knee = (reach * reach - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(cos_knee >= -1.0 && cos_knee <= 1.0)) return std::nullopt;
  const double w = std::hypot(r.y(), r.z());
  if (!(r.z() > 0)) return std::nullopt;  // the hip must be above the ankle in the sole's axes
  LegAngles q{};
  const auto set = [&q](LegJoint j, double v) { q[static_cast<std::size_t>(j)] = v; };
  const double knee = std::acos(cos_knee);
  const double ankle_roll = std::atan2(r.y(), r.z());
  // w + i(-u) = exp(i ankle_pitch) (l1 exp(i knee) + l2).
  const double ankle_pitch =
      std::atan2(-r.x(), w) - std::atan2(l1 * std::sin(knee), l1 * std::cos(knee) + l2);
  // The hip's rotation Rz(yaw) Rx(roll) Ry(pitch) is what remains of the sole's.
  const Eigen::Matrix3d hip =
      sole * rot_x(ankle_roll).transpose() * rot_y(knee + ankle_pitch).transpose();
  const double hip_yaw = std::atan2(-hip(0, 1), hip(1, 1));
  const double hip_roll = std::atan2(hip(2, 1), std::hypot(hip(0, 1), hip(1, 1)));
  const double hip_pitch = std::atan2(-hip(2, 0), hip(2, 2));
  set(LegJoint::kHipYaw, hip_yaw);
  set(LegJoint::kHipRoll, hip_roll);
  set(LegJoint::kHipPitch, hip_pitch);
  set(LegJoint::kKnee, knee);
  set(LegJoint::kAnklePitch, ankle_pitch);
  set(LegJoint::kAnkleRoll, ankle_roll);
  return q;
}

}  // namespace stereowalk::kinematics
