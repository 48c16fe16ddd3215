// SPDX-License-Identifier: Apache-2.0
// `stereowalk nav`: the closed navigation loop on a world (the paper's section VIII): the robot
// walks to the goal seeing only through the simulated stereo head.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "camera_option.hpp"
#include "commands.hpp"
#include "stereowalk/board/fpga.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/mapping/map_files.hpp"
#include "stereowalk/nav/nav_loop.hpp"
#include "stereowalk/nav/nav_video.hpp"

#ifndef STEREOWALK_SOURCE_DIR
#define STEREOWALK_SOURCE_DIR "."
#endif

namespace stereowalk::cli {

namespace {

struct NavOptions {
  std::string world = "robodex";
  std::uint64_t seed = 1;
  std::string engine = "model";
  int max_steps = 250;
  int snapshot_every = 30;
  int supersample = 2;
  int video_every = 3;  // camera frames per video frame (10 frames/s: plays in real time)
  std::filesystem::path out, camera;
  bool json = false;
  bool scan_match = false;
  bool odometry_only = false;
};

nlohmann::json metrics_json(const nav::NavMetrics& m, const nav::NavWorld& w,
                            const nav::StereoHead::Stats& head, nav::Engine engine) {
  const auto per_frame = [&](double total) {
    return m.frames ? total / static_cast<double>(m.frames) : 0.0;
  };
  return {{"world", w.name},
          {"engine", nav::engine_name(engine)},
          {"status", m.status},
          {"reached", m.reached},
          {"distance_to_goal_m", m.distance_to_goal},
          {"collisions", m.collisions},
          {"min_clearance_m", m.min_clearance},
          {"walked_length_m", m.walked_length},
          {"shortest_length_m", m.shortest_length},
          {"reachable_keeping_margin", m.reachable},
          {"path_ratio", m.shortest_length > 0 ? m.walked_length / m.shortest_length : 0.0},
          {"steps", m.steps},
          {"frames", m.frames},
          {"frames_processed", m.frames_processed},
          {"images_dropped", m.images_dropped},
          {"joints_dropped", m.joints_dropped},
          {"floor_from_prior", m.floor_from_prior},
          {"obstacle_points", m.obstacle_points},
          {"false_obstacle_points", m.false_obstacle_points},
          {"cells_never_seen", m.cells_never_seen},
          {"pose_corrections", m.pose_corrections},
          {"view_registrations", m.view_registrations},
          {"view_corrections", m.view_corrections},
          {"view_yaw_error_rms_deg", m.view_yaw_error_rms * 180 / std::numbers::pi},
          {"estimate_error_m", m.estimate_error},
          {"frames_misnumbered", m.frames_misnumbered},
          {"board",
           {{"frames", head.frames},
            {"frames_mismatched_rtl_vs_model", head.frames_mismatched},
            {"fpga_cycles", head.cycles},
            {"link_requests", head.link.requests},
            {"link_retries", head.link.retries}}},
          {"ms_per_frame",
           {{"render", per_frame(m.times.render)},
            {"stereo_board", per_frame(m.times.stereo)},
            {"video", per_frame(m.times.video)},
            {"host_perception", per_frame(m.times.perception)},
            {"host_mapping", per_frame(m.times.mapping)},
            {"host_planning", per_frame(m.times.planning)}}}};
}

void run_nav(const NavOptions& o) {
  const nav::Engine engine = *nav::parse_engine(o.engine);  // (CLI11 checked the name)
  if (!nav::engine_available(engine))
    throw InputError("--engine rtl: this build has no Verilated RTL (configure with "
                     "STEREOWALK_RTL=ON and Verilator installed)");
  const nav::NavWorld world = nav::load_nav_world(
      o.world, o.seed, std::filesystem::path(STEREOWALK_SOURCE_DIR) / "configs" / "worlds");
  nav::NavSettings settings;
  settings.seed = o.seed;
  settings.max_steps = o.max_steps;
  settings.engine = engine;
  settings.supersample = o.supersample;
  settings.correct_odometry = o.scan_match;
  settings.register_views = !o.odometry_only && !o.scan_match;
  std::optional<CameraRectification> rect;
  if (!o.camera.empty()) {
    const board::EngineShape shape = board::engine_shape();
    rect = load_camera_rectification(o.camera, shape.width, shape.height);
    settings.calibrated_camera = rect->camera;
  }
  nav::NavRun run(world, settings);

  io::OutputSet outputs(o.out.empty() ? std::filesystem::path(".") : o.out);
  // The video grows during the run under a temporary name and takes its place with the rest.
  std::unique_ptr<nav::NavVideo> video;
  std::filesystem::path video_partial;
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    video_partial = o.out / ".run.partial.avi";
    video = std::make_unique<nav::NavVideo>(video_partial, 30.0 / o.video_every);
  }
  struct RemovePartial {
    const std::filesystem::path& path;
    ~RemovePartial() {
      std::error_code ignored;
      if (!path.empty()) std::filesystem::remove(path, ignored);
    }
  } remove_partial{video_partial};
  std::vector<std::pair<std::string, mapping::GridMap>> snapshots;
  std::vector<std::vector<Eigen::Vector2d>> snapshot_plans;
  std::vector<Eigen::Vector3d> snapshot_poses;
  const bool progress = !o.json && isatty(STDERR_FILENO);
  while (run.advance()) {
    const auto& m = run.metrics();
    if (!o.out.empty() && m.frames % static_cast<std::uint64_t>(o.snapshot_every) == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "snapshots/grid_%05llu.png",
                    static_cast<unsigned long long>(m.frames));
      snapshots.emplace_back(name, run.map());
      snapshot_plans.push_back(run.plan());
      snapshot_poses.push_back(run.estimated_pose());
    }
    if (video && m.frames % static_cast<std::uint64_t>(o.video_every) == 0) {
      const mapping::GridMap map = run.map();
      char caption[160];
      std::snprintf(caption, sizeof caption,
                    "%s  frame %llu  step %llu  %.2f m to the goal  collisions %d",
                    world.name.c_str(), static_cast<unsigned long long>(m.frames),
                    static_cast<unsigned long long>(m.steps), m.distance_to_goal, m.collisions);
      video->add({&run.left_image(), &run.disparity(), &map, run.plan(), run.estimated_pose(),
                  caption});
    }
    if (progress) {
      // A bar of the steps allowed, and where the walk is.
      const int width = 30;
      const int filled = static_cast<int>(
          width * std::min<double>(1.0, static_cast<double>(m.steps) / o.max_steps));
      std::fprintf(stderr, "\rnav [%.*s%*s] step %4llu/%d, frame %5llu, %.2f m to the goal  ",
                   filled, "##############################", width - filled, "",
                   static_cast<unsigned long long>(m.steps), o.max_steps,
                   static_cast<unsigned long long>(m.frames), m.distance_to_goal);
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  const nav::NavMetrics& m = run.metrics();
  const nlohmann::json j = metrics_json(m, world, run.head_stats(), engine);

  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out / "snapshots");
    for (std::size_t i = 0; i < snapshots.size(); ++i) {
      mapping::GridPngOptions png;
      png.path = snapshot_plans[i];
      png.robot = mapping::RobotPose2d{snapshot_poses[i].head<2>(), snapshot_poses[i].z()};
      outputs.add(snapshots[i].first, [&, i](const auto& path) {
        mapping::write_grid_png(path, snapshots[i].second, png);
      });
    }
    outputs.add("metrics.json", [&](const auto& path) {
      std::ofstream out(path);
      out << j.dump(2) << "\n";
      if (!out) throw io::IoError(path, "write failed");
    });
    outputs.add("trajectory.csv", [&](const auto& path) {
      std::ofstream out(path);
      out << "frame,true_x,true_y,true_yaw,est_x,est_y,est_yaw,head_pan,head_tilt,clearance\n";
      for (const auto& t : run.trajectory())
        out << t.frame << ',' << t.truth.x() << ',' << t.truth.y() << ',' << t.truth.z() << ','
            << t.estimate.x() << ',' << t.estimate.y() << ',' << t.estimate.z() << ','
            << t.head_pan << ',' << t.head_tilt << ',' << t.clearance << '\n';
      if (!out) throw io::IoError(path, "write failed");
    });
    const mapping::GridMap final_map = run.map();
    mapping::GridPngOptions png;
    png.path = run.plan();
    png.robot = mapping::RobotPose2d{run.estimated_pose().head<2>(), run.estimated_pose().z()};
    outputs.add("map.png",
                [&](const auto& path) { mapping::write_grid_png(path, final_map, png); });
    // The true world from above with the true walked path (the host never sees this one).
    std::vector<Eigen::Vector2d> walked;
    for (const auto& t : run.trajectory())
      if (walked.empty() || (t.truth.head<2>() - walked.back()).norm() >= 0.02)
        walked.push_back(t.truth.head<2>());
    const mapping::GridMap truth = nav::true_world_map(world, 0.02, walked);
    mapping::GridPngOptions world_png;
    world_png.pixels_per_cell = 2;
    world_png.path = walked;
    world_png.arrow_spacing_cells = 15;
    world_png.robot_length_cells = 12;
    world_png.robot = mapping::RobotPose2d{run.trajectory().back().truth.head<2>(),
                                           run.trajectory().back().truth.z()};
    outputs.add("world.png",
                [&](const auto& path) { mapping::write_grid_png(path, truth, world_png); });
    video->close();
    outputs.add("run.avi", [&](const auto& path) { std::filesystem::rename(video_partial, path); });
    outputs.commit();
    // (Atomic on its own: YAML and PGM take their places together, under the YAML's name.)
    mapping::write_map_server(o.out / "map.yaml", final_map);
  }
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("nav: %s: %s after %llu steps (%llu frames), %.2f m from the goal; %d collisions, "
                "closest %.3f m; walked %.2f m, shortest path %.2f m\n",
                world.name.c_str(), m.status.c_str(), static_cast<unsigned long long>(m.steps),
                static_cast<unsigned long long>(m.frames), m.distance_to_goal, m.collisions,
                m.min_clearance, m.walked_length, m.shortest_length);
    if (!o.out.empty())
      std::printf("  wrote metrics.json, trajectory.csv, map.yaml + map.pgm, map.png, world.png, "
                  "run.avi, snapshots/ to %s\n",
                  o.out.string().c_str());
  }
  if (!m.reached) throw CLI::RuntimeError(1);
}

}  // namespace

void add_nav_command(CLI::App& app) {
  auto opts = std::make_shared<NavOptions>();
  CLI::App* cmd = app.add_subcommand(
      "nav", "Walk the simulated robot to the goal of a world, seeing through the stereo head");
  cmd->add_option("--world", opts->world, "robodex, random (with --seed), or a world YAML file");
  cmd->add_option("--seed", opts->seed, "Seed of the robot's noise (and of a random world)");
  cmd->add_option("--engine", opts->engine,
                  "The stereo board's FPGA: rtl (the Verilated RTL) or model (the bit-accurate "
                  "model; the same frames, faster)")
      ->check(CLI::IsMember({"model", "rtl"}));
  cmd->add_option("--max-steps", opts->max_steps, "Give up after this many steps")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--snapshot-every", opts->snapshot_every, "Frames between grid snapshots")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--supersample", opts->supersample,
                  "Render samples per pixel side (1: 4x faster, more aliasing in the images)")
      ->check(CLI::Range(1, 8));
  cmd->add_option("--out", opts->out, "Write metrics, trajectory, map and snapshots here");
  cmd->add_option("--camera", opts->camera,
                  "camera.yaml with a calibration of the simulator's real cameras (stereowalk "
                  "calibrate on render --checkerboard pairs): the robot films raw, distorted "
                  "images and the FPGA rectifies them through this calibration's grid");
  cmd->add_flag("--json", opts->json, "Print the metrics as one JSON line");
  CLI::Option* odometry_only = cmd->add_flag(
      "--odometry-only", opts->odometry_only,
      "Walk on odometry alone, as the paper does (by default each landing's slip is measured "
      "by registering the views before and after it)");
  cmd->add_flag("--scan-match", opts->scan_match,
                "Correct the heading by registering what the cameras see against the map, "
                "instead of the views across each landing (beyond the paper)")
      ->excludes(odometry_only);
  cmd->callback([opts] { run_nav(*opts); });
}

}  // namespace stereowalk::cli
