// SPDX-License-Identifier: Apache-2.0
// `stereowalk calibrate`: the stereo head's calibration from checkerboard pairs
// (left_<id>.png / right_<id>.png, as `render --checkerboard` writes them) into camera.yaml.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stereowalk/calibration/calibration.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"

namespace stereowalk::cli {

namespace {

struct CalibrateOptions {
  std::filesystem::path images;
  std::string pattern = "9x6";
  double square = 0.03;
  std::filesystem::path out;
  bool json = false;
};

nlohmann::json lens_json(const geometry::LensIntrinsics& l, double rms) {
  return {{"fx", l.fx}, {"fy", l.fy}, {"cx", l.cx}, {"cy", l.cy},
          {"distortion", l.distortion}, {"rms_px", rms}};
}

void print_lens(const char* name, const geometry::LensIntrinsics& l, double rms) {
  const auto& d = l.distortion;
  std::printf("  %s: fx %.3f fy %.3f cx %.3f cy %.3f; k1 %.5f k2 %.5f p1 %.2e p2 %.2e k3 %.5f; "
              "RMS %.3f px\n",
              name, l.fx, l.fy, l.cx, l.cy, d[0], d[1], d[2], d[3], d[4], rms);
}

void run_calibrate(const CalibrateOptions& o) {
  calibration::Result r;
  try {
    // Errors about the options and the directory name them; those about the pairs' content
    // (calibrate) name the pairs, so say where they are.
    const calibration::BoardPattern pattern = calibration::parse_pattern(o.pattern, o.square);
    std::vector<calibration::ImagePair> pairs;
    for (const calibration::PairFiles& files : calibration::list_image_pairs(o.images))
      pairs.push_back({files.id, io::read_luma(files.left), io::read_luma(files.right)});
    try {
      r = calibration::calibrate(pairs, pattern);
    } catch (const calibration::CalibrationError& e) {
      throw calibration::CalibrationError(std::string(e.what()) + " (--images " +
                                          o.images.string() + ")");
    }
  } catch (const calibration::CalibrationError& e) {
    throw InputError(std::string("calibrate: ") + e.what());
  }
  const std::filesystem::path dir = o.out.has_parent_path() ? o.out.parent_path() : ".";
  io::OutputSet outputs(dir);
  outputs.add(o.out.filename().string(),
              [&](const auto& path) { geometry::write_camera_yaml(path, r.camera); });
  outputs.commit();

  const geometry::StereoCalibration& c = *r.camera.calibration;
  const double angle_deg = Eigen::AngleAxisd(c.rotation).angle() * 180.0 / std::numbers::pi;
  if (o.json) {
    const nlohmann::json j = {
        {"pairs", r.used.size() + r.rejected.size()},
        {"used", r.used},
        {"rejected", r.rejected},
        {"left", lens_json(c.left, r.left_rms_px)},
        {"right", lens_json(c.right, r.right_rms_px)},
        {"stereo_rms_px", r.stereo_rms_px},
        {"translation_m", {c.translation.x(), c.translation.y(), c.translation.z()}},
        {"rotation_deg", angle_deg},
        {"rectified", {{"fx", r.camera.fx}, {"fy", r.camera.fy}, {"cx", r.camera.cx},
                       {"cy", r.camera.cy}, {"baseline_m", r.camera.baseline}}},
        {"out", o.out.string()}};
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("calibrated from %zu of %zu pairs in %s\n", r.used.size(),
              r.used.size() + r.rejected.size(), o.images.string().c_str());
  if (!r.rejected.empty()) {
    std::string list;
    for (const std::string& id : r.rejected) list += " " + id;
    std::printf("  board not found in both images of:%s\n", list.c_str());
  }
  print_lens("left", c.left, r.left_rms_px);
  print_lens("right", c.right, r.right_rms_px);
  std::printf("  stereo: RMS %.3f px; right camera at T = (%.5f, %.5f, %.5f) m, turned %.3f deg\n",
              r.stereo_rms_px, c.translation.x(), c.translation.y(), c.translation.z(),
              angle_deg);
  std::printf("  rectified: fx %.3f fy %.3f cx %.3f cy %.3f, baseline %.5f m\n", r.camera.fx,
              r.camera.fy, r.camera.cx, r.camera.cy, r.camera.baseline);
  std::printf("wrote %s\n", o.out.string().c_str());
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto opts = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Calibrate the stereo head from checkerboard image pairs into camera.yaml "
                   "(lenses, the pair, the rectification)");
  cmd->add_option("--images", opts->images,
                  "Directory of pairs left_<id>.png / right_<id>.png (render --checkerboard)")
      ->required();
  cmd->add_option("--pattern", opts->pattern, "The board's inner corners, COLSxROWS")
      ->capture_default_str();
  cmd->add_option("--square", opts->square, "The board's square side, metres")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "camera.yaml to write")->required();
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([opts] { run_calibrate(*opts); });
}

}  // namespace stereowalk::cli
