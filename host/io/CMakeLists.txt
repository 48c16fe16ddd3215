# SPDX-License-Identifier: Apache-2.0
# File I/O of images, disparity maps, colour maps and point clouds (PLY); the only place cv::Mat
# meets the core types.
add_library(stereowalk_io src/image_io.cpp src/pfm.cpp src/ply.cpp src/atomic_file.cpp)
target_include_directories(stereowalk_io PUBLIC include ${CMAKE_SOURCE_DIR}/hls_cpp/include)
target_link_libraries(stereowalk_io PUBLIC stereowalk_error opencv_core PRIVATE opencv_imgcodecs opencv_imgproc
  stereowalk_warnings)
