// SPDX-License-Identifier: Apache-2.0
// `stereowalk render`: a simulated stereo pair with exact ground truth, from a named scene or
// a random one, by the ideal rectified pair or (--real-cameras) by real, distorted cameras; or
// (--checkerboard) a calibration target seen from many poses, for `stereowalk calibrate`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/calibration/calibration.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/io/pfm.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/checkerboard.hpp"
#include "stereowalk/scene/real_cameras.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::cli {

namespace {

struct RenderOptions {
  // Set when the option was given (CLI11 2.1 has no std::optional binding).
  std::optional<std::uint64_t> seed;
  std::optional<std::string> scene;
  std::uint64_t seed_value = 0;
  std::string scene_value;
  std::filesystem::path out;
  scene::SensorModel sensor;
  double head_height = 0.45;
  double pitch_deg = 30.0;
  double baseline = 0.05;
  double focal = 200.0;
  bool focal_given = false;
  bool real_cameras = false;
  bool checkerboard = false;
  int poses = 20;
  std::string pattern = "9x6";
  double square = 0.03;
};

// `--checkerboard`: the board seen by the real cameras from `poses` seeded poses.
void run_checkerboard(const RenderOptions& o) {
  if (o.scene) throw InputError("render: --checkerboard renders its own scene; drop --scene");
  if (o.focal_given)
    throw InputError("render: --checkerboard renders by the real cameras, which have their own "
                     "lenses; drop --focal");
  scene::CalibrationBoard board;
  try {  // calibrate's grammar, so that what one renders the other reads
    const calibration::BoardPattern pattern = calibration::parse_pattern(o.pattern, o.square);
    board.columns = pattern.columns;
    board.rows = pattern.rows;
    board.square = pattern.square;
  } catch (const calibration::CalibrationError& e) {
    throw InputError(std::string("render: ") + e.what());
  }
  scene::CameraRig rig;
  rig.baseline = o.baseline;
  rig.real = scene::RealCameras{};
  const std::uint64_t seed = o.seed.value_or(0);
  std::vector<scene::CameraRig> views;
  try {
    views = scene::checkerboard_views(rig, board, o.poses, seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("render --checkerboard: ") + e.what() + " (--pattern " +
                     o.pattern + ", --square " + std::to_string(o.square) + ")");
  }
  const scene::World world = scene::checkerboard_world(board);
  io::OutputSet outputs(o.out);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const scene::RenderedPair pair = scene::render(world, views[i], o.sensor, seed + i);
    char id[24];
    std::snprintf(id, sizeof id, "%03zu", i);
    outputs.add(std::string("left_") + id + ".png",
                [&](const auto& p) { io::write_png(p, pair.left); });
    outputs.add(std::string("right_") + id + ".png",
                [&](const auto& p) { io::write_png(p, pair.right); });
  }
  const geometry::StereoCamera truth = scene::true_calibration(rig);
  outputs.add("true_camera.yaml", [&](const auto& p) { geometry::write_camera_yaml(p, truth); });
  outputs.commit();
  std::printf("wrote left_000.png .. left_%03d.png, right_*.png and true_camera.yaml to %s "
              "(%d poses of a %s board of %.3f m squares, seed %llu; true rectified fx %.3f, "
              "baseline %.5f m)\n",
              o.poses - 1, o.out.string().c_str(), o.poses, o.pattern.c_str(), o.square,
              static_cast<unsigned long long>(seed), truth.fx, truth.baseline);
}

std::string scene_list() {
  std::string list;
  for (const std::string_view name : scene::scene_names())
    list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

void run_render(const RenderOptions& o) {
  if (o.checkerboard) return run_checkerboard(o);
  if (o.seed.has_value() == o.scene.has_value())
    throw InputError("render: give exactly one of --seed N (random scene) or --scene NAME (" +
                     scene_list() + ")");
  scene::World world;
  try {
    world = o.seed ? scene::make_random_scene(*o.seed) : scene::make_scene(*o.scene);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--scene: ") + e.what());
  }

  const double pitch_rad = o.pitch_deg * std::numbers::pi / 180.0;
  scene::CameraRig rig = scene::make_head_rig(o.head_height, pitch_rad);
  rig.baseline = o.baseline;
  rig.fx = o.focal;
  rig.fy = o.focal;
  if (o.real_cameras) {
    if (o.focal_given)
      throw InputError("render: --focal sets the ideal pair's focal length; --real-cameras "
                       "have their own lenses");
    rig.real = scene::RealCameras{};
  }
  // A named scene has no seed of its own; its sensor noise is seeded with 0.
  const scene::RenderedPair pair = scene::render(world, rig, o.sensor, o.seed.value_or(0));
  // Real cameras: camera.yaml is their true calibration, and the truth of its rectified view
  // (what a system rectifying with it should measure) comes beside the raw truth.
  std::optional<geometry::StereoCamera> truth;
  std::optional<scene::RectifiedTruth> rectified;
  if (o.real_cameras) {
    truth = scene::stereo_camera(rig, o.head_height, pitch_rad);
    rectified = scene::render_rectified_truth(world, rig, *truth);
  }

  io::OutputSet outputs(o.out);
  outputs.add("left.png", [&](const auto& p) { io::write_png(p, pair.left); });
  outputs.add("right.png", [&](const auto& p) { io::write_png(p, pair.right); });
  outputs.add("gt_disparity.pfm", [&](const auto& p) { io::write_pfm(p, pair.gt_disparity); });
  outputs.add("gt_depth.pfm", [&](const auto& p) { io::write_pfm(p, pair.gt_depth); });
  outputs.add("nonocc.png", [&](const auto& p) { io::write_png(p, pair.nonocc); });
  if (truth) {
    outputs.add("camera.yaml", [&](const auto& p) { geometry::write_camera_yaml(p, *truth); });
    outputs.add("rect_gt_disparity.pfm",
                [&](const auto& p) { io::write_pfm(p, rectified->disparity); });
    outputs.add("rect_gt_depth.pfm", [&](const auto& p) { io::write_pfm(p, rectified->depth); });
    outputs.add("rect_nonocc.png", [&](const auto& p) { io::write_png(p, rectified->nonocc); });
  } else {
    outputs.add("camera.yaml", [&](const auto& p) {
      scene::write_camera_yaml(p, rig, o.head_height, pitch_rad);
    });
  }
  outputs.commit();

  float lo = std::numeric_limits<float>::infinity();
  float hi = 0.0f;
  for (std::size_t i = 0; i < pair.gt_disparity.size(); ++i) {
    const float d = pair.gt_disparity.data()[i];
    if (!std::isfinite(d)) continue;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const std::string what = o.seed ? "random scene " + std::to_string(*o.seed) : "scene " + *o.scene;
  std::printf(
      "wrote left.png right.png gt_disparity.pfm gt_depth.pfm nonocc.png camera.yaml%s to %s "
      "(%s, %dx%d%s, ground-truth disparity %.1f..%.1f px)\n",
      truth ? " rect_gt_disparity.pfm rect_gt_depth.pfm rect_nonocc.png" : "",
      o.out.string().c_str(), what.c_str(), rig.width, rig.height,
      truth ? ", real cameras: raw images" : "", std::isfinite(lo) ? static_cast<double>(lo) : 0.0,
      static_cast<double>(hi));
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a simulated stereo pair with ground truth (disparity, depth, occlusion)");
  CLI::Option* seed =
      cmd->add_option("--seed", options->seed_value, "Render a random scene from this seed")
          ->check([](const std::string& text) {
            // CLI11 would wrap "-3" around to 2^64 - 3.
            return text.find('-') == std::string::npos ? std::string{}
                                                       : std::string{"must not be negative"};
          });
  CLI::Option* scene_opt =
      cmd->add_option("--scene", options->scene_value, "Render a named scene: " + scene_list());
  seed->excludes(scene_opt);
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_option("--noise", options->sensor.noise_sigma, "Sensor noise sigma, gray levels")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  cmd->add_option("--right-gain", options->sensor.right_gain, "Right camera gain")
      ->check(CLI::Range(0.1, 10.0))
      ->capture_default_str();
  cmd->add_option("--right-offset", options->sensor.right_offset,
                  "Right camera offset, gray levels")
      ->check(CLI::Range(-255.0, 255.0))
      ->capture_default_str();
  cmd->add_option("--head-height", options->head_height, "Camera height above the floor, m")
      ->check(CLI::Range(0.05, 5.0))
      ->capture_default_str();
  cmd->add_option("--pitch", options->pitch_deg, "Camera pitch, degrees, positive looks down")
      ->check(CLI::Range(-89.0, 89.0))
      ->capture_default_str();
  cmd->add_option("--baseline", options->baseline, "Stereo baseline, m")
      ->check(CLI::Range(0.001, 1.0))
      ->capture_default_str();
  CLI::Option* focal = cmd->add_option("--focal", options->focal, "Focal length, pixels")
                           ->check(CLI::Range(10.0, 5000.0))
                           ->capture_default_str();
  cmd->add_flag("--real-cameras", options->real_cameras,
                "Render raw images by real cameras (lens distortion, intrinsics of their own, "
                "the right camera turned and offset); camera.yaml is their true calibration, "
                "rect_gt_* the truth of its rectified view");
  CLI::Option* checkerboard = cmd->add_flag(
      "--checkerboard", options->checkerboard,
      "Render a checkerboard target by the real cameras from --poses poses (seeded by --seed) "
      "into left_NNN.png / right_NNN.png and true_camera.yaml, for `calibrate`");
  checkerboard->excludes(scene_opt);
  cmd->add_option("--poses", options->poses, "--checkerboard: number of poses")
      ->check(CLI::Range(1, 500))
      ->capture_default_str();
  cmd->add_option("--pattern", options->pattern,
                  "--checkerboard: the board's inner corners, COLSxROWS")
      ->capture_default_str();
  cmd->add_option("--square", options->square, "--checkerboard: square side, m")
      ->check(CLI::Range(0.005, 0.5))
      ->capture_default_str();
  cmd->add_option("--supersample", options->sensor.supersample,
                  "Anti-aliasing: N x N samples per pixel")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->callback([options, seed, scene_opt, focal] {
    options->focal_given = focal->count() > 0;
    if (seed->count() > 0) options->seed = options->seed_value;
    if (scene_opt->count() > 0) options->scene = options->scene_value;
    run_render(*options);
  });
}

}  // namespace stereowalk::cli
