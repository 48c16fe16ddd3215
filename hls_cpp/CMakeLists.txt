# SPDX-License-Identifier: Apache-2.0
# The bit-accurate fixed-point model of the stereo engine (the specification the RTL matches).
add_library(stereowalk_hls src/stereo_model.cpp src/rectify.cpp)
target_include_directories(stereowalk_hls PUBLIC include)
target_compile_definitions(stereowalk_hls PUBLIC STEREOWALK_WINDOW=${STEREOWALK_WINDOW})
target_link_libraries(stereowalk_hls PUBLIC stereowalk_regmap Threads::Threads
  PRIVATE stereowalk_warnings)
# -fopenmp-simd: honour `omp simd` on the per-disparity loops (no OpenMP runtime is used).
target_compile_options(stereowalk_hls PRIVATE -fopenmp-simd $<$<CONFIG:Release>:-O3>)
