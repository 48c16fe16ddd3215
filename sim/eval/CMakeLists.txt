# Accuracy metrics against ground truth and the OpenCV baselines (StereoBM, StereoSGBM).
add_library(stereowalk_eval src/metrics.cpp src/opencv_baselines.cpp)
target_include_directories(stereowalk_eval PUBLIC include)
target_link_libraries(stereowalk_eval PUBLIC stereowalk_hls PRIVATE opencv_core opencv_calib3d
  stereowalk_warnings)
