// SPDX-License-Identifier: Apache-2.0
// `stereowalk rectify-map`: a calibration's rectification as the FPGA loads it (the map file,
// SWRECT01: the engine's grid for both cameras), with the error of the compression.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "camera_option.hpp"
#include "commands.hpp"
#include "stereowalk/board/fpga.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/rectification/rectify_map.hpp"

namespace stereowalk::cli {

namespace {

struct RectifyMapOptions {
  std::filesystem::path camera, out;
  bool json = false;
};

void run_rectify_map(const RectifyMapOptions& o) {
  const board::EngineShape shape = board::engine_shape();
  const CameraRectification r = load_camera_rectification(o.camera, shape.width, shape.height);
  if (o.out.filename().empty()) throw InputError("--out " + o.out.string() + ": not a file name");
  io::OutputSet outputs(o.out.parent_path().empty() ? std::filesystem::path(".")
                                                    : o.out.parent_path());
  outputs.add(o.out.filename().string(), [&](const auto& p) {
    rectification::write_map_file(p, r.fit.map, shape.width, shape.height);
  });
  outputs.commit();
  if (o.json) {
    nlohmann::json j = rectification_json(r);
    const auto side = [](const rectification::GridFit& f) {
      return nlohmann::json{{"max_error_px", f.max_error_px},
                            {"rms_error_px", f.rms_error_px},
                            {"max_shift_px", f.max_shift_px},
                            {"vertical_reach", f.vertical_reach}};
    };
    j["left"] = side(r.fit.left);
    j["right"] = side(r.fit.right);
    j["grid"] = {r.fit.map.left.columns, r.fit.map.left.rows};
    j["out"] = o.out.string();
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  for (const auto& [name, f] : {std::pair{"left", &r.fit.left}, std::pair{"right", &r.fit.right}})
    std::printf("rectify-map: %s: the grid is %.4f px from OpenCV's map at most (%.4f RMS); "
                "sources up to %.2f px away, rows up to %d\n",
                name, f->max_error_px, f->rms_error_px, f->max_shift_px, f->vertical_reach);
  std::printf("rectify-map: wrote %s (%dx%d nodes per camera, the band reaches %d rows)\n",
              o.out.string().c_str(), r.fit.map.left.columns, r.fit.map.left.rows,
              hls::rect_band_reach(hls::kRectDefaultBandRows));
}

}  // namespace

void add_rectify_map_command(CLI::App& app) {
  auto opts = std::make_shared<RectifyMapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "rectify-map", "A calibration's rectification as the FPGA's map (grid) file, with its error");
  cmd->add_option("--camera", opts->camera, "camera.yaml with a calibration")->required();
  cmd->add_option("--out", opts->out, "The map file to write (SWRECT01)")->required();
  cmd->add_flag("--json", opts->json, "Print one JSON line instead of text");
  cmd->callback([opts] { run_rectify_map(*opts); });
}

}  // namespace stereowalk::cli
