# SPDX-License-Identifier: Apache-2.0
# The engine's BT.656-style video output (docs/video-format.md): reference encoder and decoder.
# Pure host code: only the model's plain types (Plane, DisparityFrame, EngineParams, Flag).
add_library(stereowalk_video src/bt656.cpp)
target_include_directories(stereowalk_video PUBLIC include)
target_link_libraries(stereowalk_video PUBLIC stereowalk_hls PRIVATE stereowalk_warnings)
