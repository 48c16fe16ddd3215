# SPDX-License-Identifier: Apache-2.0
# Accuracy metrics against ground truth, sparsification, the OpenCV baselines (StereoBM,
# StereoSGBM), stereo data set folders (dataset.yaml) and plots (PNG: histograms, sparsification).
add_library(stereowalk_eval src/metrics.cpp src/opencv_baselines.cpp src/histogram_plot.cpp
  src/sparsification.cpp src/sparsification_plot.cpp src/stereo_dataset.cpp)
target_include_directories(stereowalk_eval PUBLIC include)
target_link_libraries(stereowalk_eval PUBLIC stereowalk_hls PRIVATE opencv_core opencv_calib3d
  opencv_imgproc opencv_imgcodecs stereowalk_io
  stereowalk_warnings)

# The floor extraction against ground truth (the paper's figure 7): robot, renderer, engine
# model, host perception.
add_library(stereowalk_floor_eval src/floor_evaluation.cpp)
target_include_directories(stereowalk_floor_eval PUBLIC include)
target_link_libraries(stereowalk_floor_eval PUBLIC stereowalk_geometry stereowalk_scene
  PRIVATE stereowalk_perception stereowalk_robot stereowalk_kinematics stereowalk_hls
  stereowalk_warnings)
