// `stereowalk evaluate`: the model and OpenCV's StereoBM / StereoSGBM against ground truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "engine_config.hpp"
#include "stereowalk/eval/metrics.hpp"
#include "stereowalk/eval/opencv_baselines.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/pfm.hpp"

namespace stereowalk::cli {

namespace {

struct EvaluateOptions {
  std::filesystem::path left, right, truth, mask, config, out;
  double truth_scale = 1.0;
  bool json = false;
};

// PFM as is; an 8/16-bit image divided by the scale, 0 = unknown (Middlebury gt.pgm).
Plane<float> load_truth(const std::filesystem::path& path, double scale) {
  if (path.extension() == ".pfm") return io::read_pfm(path);
  const Plane<std::uint16_t> raw = io::read_gray16(path);
  Plane<float> out(raw.width(), raw.height(), std::numeric_limits<float>::infinity());
  for (int y = 0; y < raw.height(); ++y)
    for (int x = 0; x < raw.width(); ++x)
      if (raw.at(x, y) != 0) out.at(x, y) = static_cast<float>(raw.at(x, y) / scale);
  return out;
}

void run_evaluate(const EvaluateOptions& o) {
  const EngineConfig config = o.config.empty() ? EngineConfig{} : load_engine_config(o.config);
  const Plane<std::uint8_t> left = io::read_luma(o.left);
  const Plane<std::uint8_t> right = io::read_luma(o.right);
  const Plane<float> truth = load_truth(o.truth, o.truth_scale);
  Plane<std::uint8_t> mask;
  if (!o.mask.empty()) {
    const Plane<std::uint16_t> m = io::read_gray16(o.mask);
    mask = Plane<std::uint8_t>(m.width(), m.height());
    for (int y = 0; y < m.height(); ++y)
      for (int x = 0; x < m.width(); ++x) mask.at(x, y) = m.at(x, y) != 0 ? 255 : 0;
  }
  if (left.width() != right.width() || left.height() != right.height() ||
      truth.width() != left.width() || truth.height() != left.height() ||
      (!mask.empty() && (mask.width() != left.width() || mask.height() != left.height())))
    throw InputError("images, ground truth and mask must all have the same size");
  if (auto problem = config.params.check(left.width(), left.height(), config.window))
    throw InputError(o.left.string() + ": " + *problem);

  const hls::EngineParams& p = config.params;
  const eval::BaselineOptions bo{p.disp_min, p.disp_max - p.disp_min + 1, config.window};
  const auto model = hls::compute_disparity(left, right, p, config.window);
  const std::pair<const char*, Plane<float>> methods[] = {
      {"model", hls::disparity_to_float(model)},
      {"opencv_stereobm", eval::stereo_bm(left, right, bo)},
      {"opencv_stereosgbm", eval::stereo_sgbm(left, right, bo)}};
  if (!o.out.empty()) {
    io::OutputSet outputs(o.out);
    for (const auto& [name, disparity] : methods)
      outputs.add(std::string(name) + ".pfm", [&](const auto& path) { io::write_pfm(path, disparity); });
    outputs.commit();
  }
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, disparity] : methods) {
    const eval::DisparityMetrics m =
        eval::evaluate_disparity(disparity, truth, mask, static_cast<float>(p.disp_max));
    j[name] = {{"bad1", m.bad1}, {"bad2", m.bad2}, {"density", m.density},
               {"bad1_all", m.bad1_all}, {"rms_subpixel", m.rms}, {"scored", m.scored}};
    if (!o.json)
      std::printf("%-18s bad-1 %6.2f%%  bad-2 %6.2f%%  density %6.2f%%  sub-pixel RMS %.3f px\n",
                  name, 100 * m.bad1, 100 * m.bad2, 100 * m.density, m.rms);
  }
  if (o.json) std::printf("%s\n", j.dump().c_str());
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto opts = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Score the model, OpenCV StereoBM and StereoSGBM against ground truth");
  cmd->add_option("LEFT", opts->left, "Left image")->required();
  cmd->add_option("RIGHT", opts->right, "Right image")->required();
  cmd->add_option("--truth", opts->truth, "Ground-truth disparity: PFM, or PGM/PNG with --truth-scale")
      ->required();
  cmd->add_option("--truth-scale", opts->truth_scale, "Divide PGM/PNG ground truth by this (0 = unknown)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mask", opts->mask, "Score only pixels where this image is nonzero (nonocc.png)");
  cmd->add_option("--config", opts->config, "JSON file of stereo parameters");
  cmd->add_option("--out", opts->out, "Also write each method's disparity as METHOD.pfm here");
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([opts] { run_evaluate(*opts); });
}

}  // namespace stereowalk::cli
