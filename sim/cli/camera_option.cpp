// SPDX-License-Identifier: Apache-2.0
#include "camera_option.hpp"

#include <algorithm>
#include <string>

#include "commands.hpp"
#include "stereowalk/io/io_error.hpp"

namespace stereowalk::cli {

CameraRectification load_camera_rectification(const std::filesystem::path& path, int width,
                                              int height) {
  const std::string name = "--camera " + path.string();
  geometry::StereoCamera camera;
  try {
    camera = geometry::read_camera_yaml(path);
  } catch (const io::IoError& e) {
    throw InputError("--camera: " + std::string(e.what()));
  }
  if (!camera.calibration)
    throw InputError(name + ": no calibration in it (it describes input that is already "
                     "rectified; run without --camera, or make one with stereowalk calibrate)");
  if (camera.image_width != width || camera.image_height != height)
    throw InputError(name + ": calibrated for " + std::to_string(camera.image_width) + "x" +
                     std::to_string(camera.image_height) + " images, these are " +
                     std::to_string(width) + "x" + std::to_string(height));
  CameraRectification r{camera, rectification::fit_stereo_map(*camera.calibration, width, height)};
  const int band_reach = hls::rect_band_reach(hls::kRectDefaultBandRows);
  if (r.fit.vertical_reach() > band_reach)
    throw InputError(name + ": its rectification samples rows up to " +
                     std::to_string(r.fit.vertical_reach()) + " away, the engine's band of " +
                     std::to_string(hls::kRectDefaultBandRows) + " line buffers reaches " +
                     std::to_string(band_reach));
  if (r.fit.left.saturated_nodes + r.fit.right.saturated_nodes > 0)
    throw InputError(name + ": its rectification samples outside the map's range "
                     "(-512..511 px)");
  return r;
}

nlohmann::json rectification_json(const CameraRectification& r) {
  return {{"grid_max_error_px", r.fit.max_error_px()},
          {"grid_rms_error_px", std::max(r.fit.left.rms_error_px, r.fit.right.rms_error_px)},
          {"vertical_reach", r.fit.vertical_reach()},
          {"band_reach", hls::rect_band_reach(hls::kRectDefaultBandRows)}};
}

}  // namespace stereowalk::cli
