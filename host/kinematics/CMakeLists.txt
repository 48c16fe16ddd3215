# SPDX-License-Identifier: Apache-2.0
# The Kinematics module (paper, section III.B): the humanoid's kinematic model (forward and leg
# inverse kinematics), the floor as the joint angles put it, frame synchronization of images and
# joint samples, and step odometry. Pure host code: Eigen (and geometry::Plane3d).
add_library(stereowalk_kinematics STATIC src/humanoid_model.cpp src/odometry.cpp)
target_include_directories(stereowalk_kinematics PUBLIC include)
target_link_libraries(stereowalk_kinematics PUBLIC Eigen3::Eigen stereowalk_geometry
                      PRIVATE stereowalk_warnings)
