# SPDX-License-Identifier: Apache-2.0
# Stereo calibration from checkerboard pairs (OpenCV calib3d; cv::Mat inside only, Eigen and
# Plane at the interface) and the ideal rectification of a calibrated pair.
add_library(stereowalk_calibration STATIC src/calibration.cpp)
target_include_directories(stereowalk_calibration PUBLIC include)
target_link_libraries(stereowalk_calibration PUBLIC stereowalk_error stereowalk_geometry stereowalk_hls Eigen3::Eigen
                      PRIVATE opencv_calib3d opencv_imgproc opencv_core
                      stereowalk_warnings)
