// `stereowalk render`: a simulated stereo pair with exact ground truth, from a named scene or
// a random one.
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

#include "commands.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/pfm.hpp"
#include "stereowalk/scene/camera_rig.hpp"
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
};

std::string scene_list() {
  std::string list;
  for (const std::string_view name : scene::scene_names())
    list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

void run_render(const RenderOptions& o) {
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
  // A named scene has no seed of its own; its sensor noise is seeded with 0.
  const scene::RenderedPair pair = scene::render(world, rig, o.sensor, o.seed.value_or(0));

  io::OutputSet outputs(o.out);
  outputs.add("left.png", [&](const auto& p) { io::write_png(p, pair.left); });
  outputs.add("right.png", [&](const auto& p) { io::write_png(p, pair.right); });
  outputs.add("gt_disparity.pfm", [&](const auto& p) { io::write_pfm(p, pair.gt_disparity); });
  outputs.add("gt_depth.pfm", [&](const auto& p) { io::write_pfm(p, pair.gt_depth); });
  outputs.add("nonocc.png", [&](const auto& p) { io::write_png(p, pair.nonocc); });
  outputs.add("camera.yaml",
              [&](const auto& p) { scene::write_camera_yaml(p, rig, o.head_height, pitch_rad); });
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
      "wrote left.png right.png gt_disparity.pfm gt_depth.pfm nonocc.png camera.yaml to %s "
      "(%s, %dx%d, ground-truth disparity %.1f..%.1f px)\n",
      o.out.string().c_str(), what.c_str(), rig.width, rig.height,
      std::isfinite(lo) ? static_cast<double>(lo) : 0.0, static_cast<double>(hi));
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
  cmd->add_option("--focal", options->focal, "Focal length, pixels")
      ->check(CLI::Range(10.0, 5000.0))
      ->capture_default_str();
  cmd->add_option("--supersample", options->sensor.supersample,
                  "Anti-aliasing: N x N samples per pixel")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->callback([options, seed, scene_opt] {
    if (seed->count() > 0) options->seed = options->seed_value;
    if (scene_opt->count() > 0) options->scene = options->scene_value;
    run_render(*options);
  });
}

}  // namespace stereowalk::cli
