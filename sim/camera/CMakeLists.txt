# SPDX-License-Identifier: Apache-2.0
# The camera sensor model: the registers of regmap/camera_regs.toml behind an SCCB interface, the
# sensor's response to the rendered scene (gain, exposure, white balance under a tinted
# illuminant, read noise) and its automatic gain and white balance.
add_library(stereowalk_camera src/camera_sensor.cpp)
target_include_directories(stereowalk_camera PUBLIC include)
target_link_libraries(stereowalk_camera PUBLIC stereowalk_hls stereowalk_regmap
  PRIVATE stereowalk_scene stereowalk_warnings)
