// SPDX-License-Identifier: Apache-2.0
// Step odometry (paper, section III.B: "odometry information computed by integrating the fTb
// transformation for each step taken by the robot").
//
// The estimate is the support foot's pose in the world, a pose on the floor (x, y, yaw; see
// planar_pose.hpp). While a foot supports the robot it stays put and the body moves over it:
//   world_from_body = world_from_support_foot * foot_from_body(angles, support).
// When a sample names the other foot as support (a step is completed), the step
//   old_foot_from_new_foot = foot_from_body(angles, old) * foot_from_body(angles, new)^-1,
// from that one sample's angles, projected onto the floor (both feet stand on it), is composed
// onto world_from_support_foot. What the joints cannot see (a foot slipping on the floor, a
// miscalibrated joint) makes the estimate drift, as on the real robot.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "stereowalk/kinematics/humanoid_model.hpp"
#include "stereowalk/kinematics/joint_sample.hpp"

namespace stereowalk::kinematics {

class Odometry {
 public:
  // Starts with `support` standing at world_from_support_foot (projected onto the floor) in the
  // nominal standing posture. Throws std::invalid_argument for a model validate() refuses.
  Odometry(const HumanoidModel& model, const Eigen::Isometry3d& world_from_support_foot,
           Foot support);

  // One joint sample, in frame order (missed samples only lose what happened between them; a
  // missed step change is taken from the next sample, whose swing foot may have lifted already).
  void update(const JointAngles& angles, Foot support_foot);
  void update(const JointSample& sample) { update(sample.angles, sample.support_foot); }

  const Eigen::Isometry3d& world_from_support_foot() const { return world_from_support_foot_; }
  Foot support_foot() const { return support_foot_; }
  std::uint64_t steps() const { return steps_; }
  // The last step's old_foot_from_new_foot as composed (identity before the first step).
  const Eigen::Isometry3d& last_step() const { return last_step_; }
  const JointAngles& angles() const { return angles_; }

  // With the last sample's angles.
  Eigen::Isometry3d world_from_body() const;
  Eigen::Isometry3d world_from_camera() const;

 private:
  HumanoidModel model_;
  Eigen::Isometry3d world_from_support_foot_;
  Foot support_foot_;
  JointAngles angles_;
  std::uint64_t steps_ = 0;
  Eigen::Isometry3d last_step_ = Eigen::Isometry3d::Identity();
};

}  // namespace stereowalk::kinematics
