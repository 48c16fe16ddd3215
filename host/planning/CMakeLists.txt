# SPDX-License-Identifier: Apache-2.0
# Path planning (A* on the potential field, shortcuts), head motion, and the MovingAI benchmark
# files. On mapping::GridMap; no OpenCV.
add_library(stereowalk_planning STATIC src/planner.cpp src/head_motion.cpp src/movingai.cpp)
target_include_directories(stereowalk_planning PUBLIC include)
target_link_libraries(stereowalk_planning PUBLIC stereowalk_mapping Eigen3::Eigen
                      PRIVATE stereowalk_io stereowalk_warnings)
