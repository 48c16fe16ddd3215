# SPDX-License-Identifier: Apache-2.0
# The rectification map for the FPGA: OpenCV's full maps (calib3d's initUndistortRectifyMap,
# cv::Mat inside this library only) compressed into the engine's grid, the map file, and its
# upload through the serial link.
add_library(stereowalk_rectification STATIC src/rectify_map.cpp src/map_upload.cpp)
target_include_directories(stereowalk_rectification PUBLIC include)
target_link_libraries(stereowalk_rectification PUBLIC stereowalk_hls Eigen3::Eigen stereowalk_io
                      stereowalk_link stereowalk_regmap stereowalk_geometry
                      PRIVATE opencv_core opencv_calib3d stereowalk_warnings)
