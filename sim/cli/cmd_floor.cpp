// SPDX-License-Identifier: Apache-2.0
// `stereowalk floor`: the floor plane of one disparity image by randomized Hough transform, and
// every point classified (floor, obstacle, hole, overhead), optionally written as a PLY cloud.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stereowalk/geometry/plane.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/pfm.hpp"
#include "stereowalk/io/ply.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/perception/speckle_filter.hpp"

namespace stereowalk::cli {

namespace {

struct FloorOptions {
  std::filesystem::path disparity, reliability, camera, ply;
  int min_reliability = 0;
  int refine = 2;
  int speckle_region = perception::SpeckleFilterSettings{}.min_region;
  int edge_radius = perception::EdgeFilterSettings{}.radius;
  std::uint64_t seed = 1;
  bool json = false;
};

constexpr double kDeg = 180.0 / std::numbers::pi;

io::Rgb class_colour(perception::PointClass c) {
  switch (c) {
    case perception::PointClass::kFloor: return {150, 150, 150};
    case perception::PointClass::kObstacle: return {220, 40, 30};
    case perception::PointClass::kHole: return {40, 80, 230};
    case perception::PointClass::kOverhead: return {240, 200, 40};
  }
  return {255, 255, 255};
}

void run_floor(const FloorOptions& o) {
  const geometry::StereoCamera camera = geometry::read_camera_yaml(o.camera);
  const Plane<float> disparity = io::read_pfm(o.disparity);
  if (disparity.width() != camera.image_width || disparity.height() != camera.image_height)
    throw InputError(o.disparity.string() + ": " + std::to_string(disparity.width()) + "x" +
                     std::to_string(disparity.height()) + " disparity for the " +
                     std::to_string(camera.image_width) + "x" +
                     std::to_string(camera.image_height) + " camera of " + o.camera.string());
  std::optional<Plane<std::uint8_t>> reliability;
  if (!o.reliability.empty()) {
    reliability = io::read_luma(o.reliability);
    if (reliability->width() != disparity.width() || reliability->height() != disparity.height())
      throw InputError(o.reliability.string() + ": not the size of " + o.disparity.string());
  }
  if (camera.camera_height.has_value() != camera.camera_pitch.has_value())
    throw InputError(o.camera.string() +
                     ": camera_height and camera_pitch make the prior together; give both or none");
  std::optional<perception::KinematicPrior> prior;
  if (camera.camera_height)
    prior = perception::KinematicPrior{
        geometry::plane_below(*camera.camera_height, *camera.camera_pitch)};

  perception::FloorSettings settings;
  settings.seed = o.seed;
  settings.refine_iterations = o.refine;
  perception::FloorExtractor extractor(camera, settings);
  const auto all_points = geometry::disparity_to_points(
      disparity, reliability ? &*reliability : nullptr, camera,
      static_cast<std::uint8_t>(o.min_reliability));

  // As the nav loop does: speckles, then the edge bands.
  using Clock = std::chrono::steady_clock;
  const auto t_speckle = Clock::now();
  perception::SpeckleFilterSettings speckle;
  speckle.min_region = o.speckle_region;
  const std::vector<geometry::CameraPoint> unspeckled =
      o.speckle_region > 0 ? perception::drop_speckles(all_points, camera, speckle) : all_points;
  const auto t_edge = Clock::now();
  perception::EdgeFilterSettings edge;
  edge.radius = o.edge_radius;
  const std::vector<geometry::CameraPoint> points =
      o.edge_radius > 0 ? perception::drop_edge_bands(unspeckled, camera, edge) : unspeckled;
  const auto t0 = Clock::now();
  const perception::FloorEstimate estimate = extractor.extract(points, prior);
  const auto t1 = Clock::now();
  std::vector<perception::FloorPoint> classified;
  if (estimate.source != perception::FloorSource::kNone)
    classified = extractor.classify(points, estimate.floor);
  const auto t2 = Clock::now();
  const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };

  long counts[4] = {0, 0, 0, 0};
  for (const auto& p : classified) ++counts[static_cast<int>(p.point_class)];

  if (!o.ply.empty()) {  // empty when there is no floor: no stale cloud stays behind
    std::vector<io::PlyPoint> cloud;
    cloud.reserve(classified.size());
    for (const auto& p : classified)
      cloud.push_back({{p.position.x(), p.position.y(), p.position.z()},
                       class_colour(p.point_class)});
    const std::filesystem::path dir = o.ply.has_parent_path() ? o.ply.parent_path() : ".";
    io::OutputSet outputs(dir);
    outputs.add(o.ply.filename().string(),
                [&](const auto& path) { io::write_ply(path, cloud); });
    outputs.commit();
  }

  const geometry::CameraAttitude a = geometry::attitude_over(estimate.floor);
  const Eigen::Vector3d& n = estimate.floor.normal;
  const bool found = estimate.source != perception::FloorSource::kNone;
  if (o.json) {
    nlohmann::json j = {{"source", perception::floor_source_name(estimate.source)},
                        {"points", points.size()},
                        {"speckle_points", all_points.size() - unspeckled.size()},
                        {"edge_band_points", unspeckled.size() - points.size()},
                        {"speckle_filter_ms", ms(t_edge - t_speckle)},
                        {"edge_filter_ms", ms(t0 - t_edge)},
                        {"inlier_fraction", estimate.inlier_fraction},
                        {"extract_ms", ms(t1 - t0)},
                        {"classify_ms", ms(t2 - t1)},
                        {"note", estimate.note}};
    if (found) {
      j["normal"] = {n.x(), n.y(), n.z()};
      j["distance_m"] = estimate.floor.distance;
      j["camera_height_m"] = a.height;
      j["camera_pitch_deg"] = a.pitch * kDeg;
      j["camera_roll_deg"] = a.roll * kDeg;
      j["classes"] = {{"floor", counts[0]}, {"obstacle", counts[1]}, {"hole", counts[2]},
                      {"overhead", counts[3]}};
    }
    nlohmann::json layers = nlohmann::json::array();
    for (const auto& l : estimate.layers)
      layers.push_back({{"points", l.points}, {"samples", l.samples}, {"votes", l.votes},
                        {"peak_votes", l.peak_votes}, {"stopped", l.stopped}});
    j["layers"] = layers;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("floor: %s from %zu points (%zu more dropped as speckles, %zu along depth "
                "edges)%s%s\n",
                perception::floor_source_name(estimate.source), points.size(),
                all_points.size() - unspeckled.size(), unspeckled.size() - points.size(),
                estimate.note.empty() ? "" : ": ", estimate.note.c_str());
    if (found) {
      std::printf("  plane (camera frame): normal (%.4f, %.4f, %.4f), distance %.4f m\n", n.x(),
                  n.y(), n.z(), estimate.floor.distance);
      std::printf("  camera over it: height %.4f m, pitch %.2f deg, roll %.2f deg\n", a.height,
                  a.pitch * kDeg, a.roll * kDeg);
      std::printf("  inliers %.1f%%; floor %ld, obstacle %ld, hole %ld, overhead %ld points\n",
                  100 * estimate.inlier_fraction, counts[0], counts[1], counts[2], counts[3]);
    }
    for (std::size_t i = 0; i < estimate.layers.size(); ++i) {
      const auto& l = estimate.layers[i];
      std::printf("  layer %zu: %d points, %d triples, %d votes, peak %d votes (%s)\n", i,
                  l.points, l.samples, l.votes, l.peak_votes,
                  l.stopped ? "stopped" : "sample budget");
    }
    std::printf("  time: speckle filter %.2f ms, edge filter %.2f ms, extraction %.2f ms, "
                "classification %.2f ms\n",
                ms(t_edge - t_speckle), ms(t0 - t_edge), ms(t1 - t0), ms(t2 - t1));
    if (!o.ply.empty())
      std::printf("  wrote %s: %zu points (floor grey, obstacle red, hole blue, overhead "
                  "yellow; floor frame)\n",
                  o.ply.string().c_str(), classified.size());
  }
  if (!found) throw CLI::RuntimeError(1);
}

}  // namespace

void add_floor_command(CLI::App& app) {
  auto opts = std::make_shared<FloorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "floor", "Find the floor plane of a disparity image (randomized Hough transform) and "
               "classify its points");
  cmd->add_option("--disparity", opts->disparity, "Disparity in pixels (PFM, +inf = none)")
      ->required();
  cmd->add_option("--reliability", opts->reliability,
                  "Reliability image (8-bit PNG); without it every pixel weighs the same");
  cmd->add_option("--camera", opts->camera,
                  "camera.yaml (intrinsics, baseline; camera_height and camera_pitch = prior)")
      ->required();
  cmd->add_option("--ply", opts->ply, "Write the points in floor coordinates, coloured by class");
  cmd->add_option("--min-reliability", opts->min_reliability, "Ignore pixels below this")
      ->check(CLI::Range(0, 255));
  cmd->add_option("--refine", opts->refine,
                  "Least-squares passes after the Hough peak (0 = the paper's weighted mean)")
      ->check(CLI::Range(0, 10));
  cmd->add_option("--speckle-region", opts->speckle_region,
                  "Drop the points of regions of like disparity smaller than this (pixels): "
                  "patches of wrong peaks (0 = keep all)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--edge-radius", opts->edge_radius,
                  "Drop points this close (pixels) to a depth edge's far side: foreground "
                  "fattening (0 = keep all)")
      ->check(CLI::Range(0, 16));
  cmd->add_option("--seed", opts->seed, "Seed of the random point triples");
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([opts] { run_floor(*opts); });
}

}  // namespace stereowalk::cli
