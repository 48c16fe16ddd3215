# SPDX-License-Identifier: Apache-2.0
# Speed of the model beside OpenCV StereoBM on the same 352x288 frame (Google Benchmark).
add_executable(bench_stereo bench_stereo.cpp)
target_link_libraries(bench_stereo PRIVATE stereowalk_hls stereowalk_eval stereowalk_scene
  opencv_core opencv_imgproc benchmark::benchmark stereowalk_warnings)

# The host's floor stage per frame; PCL's RANSAC plane beside it where PCL is installed (never
# required).
add_executable(bench_floor bench_floor.cpp)
target_link_libraries(bench_floor PRIVATE stereowalk_perception stereowalk_hls stereowalk_scene
  benchmark::benchmark stereowalk_warnings)
find_package(PCL 1.10 QUIET COMPONENTS common segmentation)
if(PCL_FOUND)
  target_compile_definitions(bench_floor PRIVATE STEREOWALK_HAS_PCL=1)
  target_include_directories(bench_floor SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(bench_floor PRIVATE ${PCL_LIBRARIES})
endif()

# The egocentric occupancy grid: one update from a frame's points, one move with a shift.
add_executable(bench_grid bench_grid.cpp)
target_link_libraries(bench_grid PRIVATE stereowalk_mapping benchmark::benchmark stereowalk_warnings)

# One A* plan on the 100 x 100 grid, the potential field.
add_executable(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE stereowalk_planning benchmark::benchmark
  stereowalk_warnings)

# The host's BT.656 decoder on one frame: spans against a byte at a time.
add_executable(bench_video bench_video.cpp)
target_link_libraries(bench_video PRIVATE stereowalk_video benchmark::benchmark stereowalk_warnings)
