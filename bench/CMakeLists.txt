# Speed of the model beside OpenCV StereoBM on the same 352x288 frame (Google Benchmark).
add_executable(bench_stereo bench_stereo.cpp)
target_link_libraries(bench_stereo PRIVATE stereowalk_hls stereowalk_eval stereowalk_scene
  benchmark::benchmark stereowalk_warnings)
