# SPDX-License-Identifier: Apache-2.0
# The host's stereo camera: camera.yaml (cv::FileStorage, the only OpenCV use here), the lens
# model (distortion, raw pixel <-> ray, rectified -> raw) and
# disparity to 3D points (Eigen).
add_library(stereowalk_geometry STATIC src/stereo_camera.cpp src/lens.cpp)
target_include_directories(stereowalk_geometry PUBLIC include)
target_link_libraries(stereowalk_geometry PUBLIC stereowalk_hls Eigen3::Eigen stereowalk_io
                      PRIVATE opencv_core stereowalk_warnings)
