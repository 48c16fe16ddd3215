// SPDX-License-Identifier: Apache-2.0
// `--camera camera.yaml` (match, cosim, nav): the calibration's rectification compressed into
// the engine's grid, checked against the engine's band, for the chosen engine to apply.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/rectification/rectify_map.hpp"

namespace stereowalk::cli {

struct CameraRectification {
  geometry::StereoCamera camera;   // the rectified geometry (disparity to depth) + calibration
  rectification::StereoMapFit fit;  // the map RAM's content and each grid's error
};

// Throws InputError naming the file: unreadable or refused camera.yaml, no calibration in it
// (a camera.yaml of already rectified input), another image size than width x height, or a
// map that needs more rows than the engine's band reaches.
CameraRectification load_camera_rectification(const std::filesystem::path& path, int width,
                                              int height);

// {"grid_max_error_px": .., "grid_rms_error_px": .., "vertical_reach": .., "band_reach": ..}
nlohmann::json rectification_json(const CameraRectification& r);

}  // namespace stereowalk::cli
