# SPDX-License-Identifier: Apache-2.0
# The simulated humanoid: true pose and joint angles while walking in discrete steps, the head,
# and its sensors as the host receives them (late, jittered, lost), deterministic from a seed.
add_library(stereowalk_robot src/robot.cpp)
target_include_directories(stereowalk_robot PUBLIC include)
target_link_libraries(stereowalk_robot PUBLIC stereowalk_kinematics stereowalk_scene Eigen3::Eigen
  PRIVATE stereowalk_warnings)
