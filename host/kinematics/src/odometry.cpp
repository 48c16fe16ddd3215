// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/kinematics/odometry.hpp"

#include "stereowalk/kinematics/planar_pose.hpp"

namespace stereowalk::kinematics {

Odometry::Odometry(const HumanoidModel& model, const Eigen::Isometry3d& world_from_support_foot,
                   Foot support)
    : model_(model),
      world_from_support_foot_(project_onto_floor(world_from_support_foot)),
      support_foot_(support),
      angles_(nominal_standing_posture(model)) {
  model_.validate();
}

void Odometry::update(const JointAngles& angles, Foot support_foot) {
  angles_ = angles;
  if (support_foot == support_foot_) return;
  const Eigen::Isometry3d old_foot_from_new_foot =
      foot_from_body(model_, angles, support_foot_) * body_from_foot(model_, angles, support_foot);
  last_step_ = project_onto_floor(old_foot_from_new_foot);
  world_from_support_foot_ = world_from_support_foot_ * last_step_;
  support_foot_ = support_foot;
  ++steps_;
}

Eigen::Isometry3d Odometry::world_from_body() const {
  return world_from_support_foot_ * foot_from_body(model_, angles_, support_foot_);
}

Eigen::Isometry3d Odometry::world_from_camera() const {
  return world_from_body() * body_from_camera(model_, angles_);
}

}  // namespace stereowalk::kinematics
