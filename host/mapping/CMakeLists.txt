# SPDX-License-Identifier: Apache-2.0
# The egocentric occupancy grid (paper, section VI), registration of a frame against it (the
# odometry's correction, beyond the paper), the dense GridMap it hands the planner, and
# map files: ROS map_server YAML + PGM, PNG pictures in the style of the paper's figure 11.
add_library(stereowalk_mapping STATIC src/occupancy_grid.cpp src/scan_match.cpp src/map_files.cpp
            src/grid_png.cpp)
target_include_directories(stereowalk_mapping PUBLIC include)
target_link_libraries(stereowalk_mapping PUBLIC stereowalk_perception stereowalk_io Eigen3::Eigen
                      PRIVATE stereowalk_warnings)
