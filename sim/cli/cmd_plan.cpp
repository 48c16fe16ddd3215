// SPDX-License-Identifier: Apache-2.0
// `stereowalk plan`: A* on the potential field (paper, section VII) on a MovingAI .map or a ROS
// map_server map, one start/goal pair or every problem of a MovingAI scenario file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/mapping/map_files.hpp"
#include "stereowalk/planning/movingai.hpp"
#include "stereowalk/planning/planner.hpp"

namespace stereowalk::cli {

namespace {

struct PlanOptions {
  std::filesystem::path map, scen, png;
  std::string start, goal;
  double alpha = 1.0;
  std::optional<double> d0;
  bool no_potential = false;
  bool no_margin = false;
  std::string unknown = "cost";
  bool json = false;
};

// "X,Y" as two numbers.
Eigen::Vector2d parse_point(const std::string& text, const char* option) {
  std::istringstream in(text);
  double x = 0, y = 0;
  char comma = 0;
  if (!(in >> x >> comma >> y) || comma != ',' || !(in >> std::ws).eof() || !std::isfinite(x) ||
      !std::isfinite(y))
    throw InputError(std::string(option) + ": expected X,Y (two numbers), got '" + text + "'");
  if (std::abs(x) > 1e7 || std::abs(y) > 1e7)
    throw InputError(std::string(option) + ": " + text +
                     " is too far from any map (|X|, |Y| <= 1e7)");
  return {x, y};
}

bool is_movingai(const std::filesystem::path& p) { return p.extension() == ".map"; }

void run_plan(const PlanOptions& o) {
  const bool movingai = is_movingai(o.map);
  if (!movingai && o.map.extension() != ".yaml" && o.map.extension() != ".yml")
    throw InputError(o.map.string() + ": expected a MovingAI .map or a map_server .yaml");
  const mapping::GridMap map =
      movingai ? planning::read_movingai_map(o.map) : mapping::read_map_server(o.map);

  planning::PlannerSettings settings;
  settings.alpha = o.alpha;
  settings.use_potential = !o.no_potential;
  settings.keep_margin = !o.no_margin && !o.no_potential;
  // In a MovingAI map a cell is the unit of length; the margin defaults to 2 cells there.
  settings.d0 = o.d0.value_or(movingai ? 2.0 : 0.2);
  settings.potential_radius = 2.0 * settings.d0;
  settings.unknown = o.unknown == "free"      ? planning::UnknownCells::kFree
                     : o.unknown == "blocked" ? planning::UnknownCells::kBlocked
                                              : planning::UnknownCells::kCost;
  if (const auto problem = settings.check()) throw InputError(*problem);
  planning::Planner planner(settings);
  using Clock = std::chrono::steady_clock;
  const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };

  if (!o.scen.empty()) {
    const auto problems = planning::read_movingai_scen(o.scen);
    nlohmann::json rows = nlohmann::json::array();
    int mismatches = 0, unreachable = 0;
    double total_ms = 0, total_length = 0, total_optimal = 0;
    std::size_t total_expanded = 0;
    const bool optimal_mode = o.no_potential && o.alpha == 1.0;
    for (std::size_t i = 0; i < problems.size(); ++i) {
      const auto& p = problems[i];
      if (p.map_width != map.width || p.map_height != map.height)
        throw InputError(o.scen.string() + ": problem " + std::to_string(i + 1) + " is for a " +
                         std::to_string(p.map_width) + "x" + std::to_string(p.map_height) +
                         " map, " + o.map.string() + " is " + std::to_string(map.width) + "x" +
                         std::to_string(map.height));
      for (const auto& [c, what] : {std::pair{p.start, "start"}, std::pair{p.goal, "goal"}})
        if (!map.contains(c.x(), c.y()) || map.at(c.x(), c.y()) >= 0.65f)
          throw InputError(o.scen.string() + ": problem " + std::to_string(i + 1) + ": the " +
                           what + " (" + std::to_string(c.x()) + ", " + std::to_string(c.y()) +
                           ") is " + (map.contains(c.x(), c.y()) ? "blocked" : "outside the map"));
      const auto t0 = Clock::now();
      const planning::PlanResult r = planner.plan(map, p.start, p.goal);
      const double t = ms(Clock::now() - t0);
      const double difference = r.length - p.optimal_length;
      const bool matches =
          p.solvable() ? r.status == planning::PlanStatus::kFound &&
                             std::abs(difference) <= std::max(1e-4, p.printed_precision)
                       : r.status == planning::PlanStatus::kUnreachable;
      mismatches += optimal_mode && !matches;
      unreachable += r.status != planning::PlanStatus::kFound &&
                     r.status != planning::PlanStatus::kFoundInsideMargin;
      total_ms += t;
      total_length += r.length;
      total_optimal += p.optimal_length;
      total_expanded += r.expanded;
      if (o.json) {
        rows.push_back({{"start", {p.start.x(), p.start.y()}},
                        {"goal", {p.goal.x(), p.goal.y()}},
                        {"status", planning::plan_status_name(r.status)},
                        {"length", r.length},
                        {"optimal", p.optimal_length},
                        {"expanded", r.expanded},
                        {"ms", t}});
      } else {
        std::printf("%5zu  (%d,%d) -> (%d,%d)  %-12s length %10.5f  optimal %10.5f  %+.2e  "
                    "%8zu expanded  %7.3f ms\n",
                    i + 1, p.start.x(), p.start.y(), p.goal.x(), p.goal.y(),
                    planning::plan_status_name(r.status), r.length, p.optimal_length,
                    difference, r.expanded, t);
      }
    }
    const nlohmann::json total = {{"problems", problems.size()},
                                  {"mismatches", mismatches},
                                  {"not_found", unreachable},
                                  {"length", total_length},
                                  {"optimal", total_optimal},
                                  {"expanded", total_expanded},
                                  {"ms", total_ms}};
    if (o.json) {
      std::printf("%s\n", nlohmann::json{{"problems", rows}, {"total", total}}.dump().c_str());
    } else {
      std::printf("total: %zu problems, length %.3f against optimal %.3f (%s), %d not found, "
                  "%zu nodes expanded, %.1f ms\n",
                  problems.size(), total_length, total_optimal,
                  optimal_mode ? (std::to_string(mismatches) + " off the optimal length").c_str()
                               : "potential or alpha on: not compared",
                  unreachable, total_expanded, total_ms);
    }
    if (mismatches > 0) throw CLI::RuntimeError(1);
    return;
  }

  if (o.start.empty() || o.goal.empty())
    throw InputError("--start and --goal are needed (or --scen)");
  const Eigen::Vector2d start_in = parse_point(o.start, "--start");
  const Eigen::Vector2d goal_in = parse_point(o.goal, "--goal");
  // Cells for a MovingAI map, metres (the map's frame) for map_server.
  const auto to_cell = [&](const Eigen::Vector2d& p) {
    return movingai ? Eigen::Vector2i(static_cast<int>(std::lround(p.x())),
                                      static_cast<int>(std::lround(p.y())))
                    : map.cell_of(p);
  };
  const Eigen::Vector2i start = to_cell(start_in), goal = to_cell(goal_in);
  if (!map.contains(start.x(), start.y()))
    throw InputError("--start " + o.start + " lies outside the map");
  const auto t0 = Clock::now();
  const planning::PlanResult r = planner.plan(map, start, goal);
  const double t = ms(Clock::now() - t0);

  if (!o.png.empty()) {
    mapping::GridPngOptions png;
    png.y_down = movingai;
    png.pixels_per_cell = std::clamp(800 / std::max(map.width, map.height), 1, 8);
    for (const auto& c : r.waypoints) png.path.push_back(map.centre_of(c.x(), c.y()));
    const Eigen::Vector2d towards =
        ((r.waypoints.size() > 1 ? r.waypoints[1] : goal) - start).cast<double>();
    png.robot = mapping::RobotPose2d{
        map.centre_of(start.x(), start.y()),
        towards.norm() > 0 ? std::atan2(towards.y(), towards.x()) : 0.0};
    const std::filesystem::path dir = o.png.has_parent_path() ? o.png.parent_path() : ".";
    io::OutputSet outputs(dir);
    outputs.add(o.png.filename().string(),
                [&](const auto& path) { mapping::write_grid_png(path, map, png); });
    outputs.commit();
  }

  const auto point = [&](const Eigen::Vector2i& c) {
    const Eigen::Vector2d m = movingai ? c.cast<double>() : map.centre_of(c.x(), c.y());
    return nlohmann::json{m.x(), m.y()};
  };
  if (o.json) {
    nlohmann::json waypoints = nlohmann::json::array();
    for (const auto& c : r.waypoints) waypoints.push_back(point(c));
    std::printf("%s\n", nlohmann::json{{"status", planning::plan_status_name(r.status)},
                                       {"length", r.length},
                                       {"waypoint_length", r.waypoint_length},
                                       {"cells", r.cells.size()},
                                       {"waypoints", waypoints},
                                       {"end", point(r.end)},
                                       {"goal_outside", r.goal_outside},
                                       {"expanded", r.expanded},
                                       {"ms", t}}
                            .dump()
                            .c_str());
  } else {
    const char* unit = movingai ? "cells" : "m";
    std::printf("plan: %s, %zu cells, length %.4f %s (%.4f %s after shortcuts, %zu waypoints), "
                "%zu nodes expanded, %.3f ms\n",
                planning::plan_status_name(r.status), r.cells.size(), r.length, unit,
                r.waypoint_length, unit, r.waypoints.size(), r.expanded, t);
    if (r.goal_outside)
      std::printf("  the goal lies outside the map: the path ends on its border at (%d, %d)\n",
                  r.end.x(), r.end.y());
    if (!o.png.empty()) std::printf("  wrote %s\n", o.png.string().c_str());
  }
  if (r.status != planning::PlanStatus::kFound &&
      r.status != planning::PlanStatus::kFoundInsideMargin)
    throw CLI::RuntimeError(1);
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto opts = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "A* on the potential field: one path, or every problem of a MovingAI scenario");
  cmd->add_option("--map", opts->map, "MovingAI .map (cells) or map_server .yaml (metres)")
      ->required();
  cmd->add_option("--start", opts->start, "Start X,Y (cells for .map, metres for .yaml)");
  cmd->add_option("--goal", opts->goal, "Goal X,Y (may lie outside the map)");
  cmd->add_option("--scen", opts->scen, "Run every problem of this MovingAI .scen file");
  cmd->add_option("--alpha", opts->alpha, "Weight of the heuristic, f = g + alpha h")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--d0", opts->d0,
                  "Safety margin of the potential (metres; cells for .map; default 0.2 m / 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-potential", opts->no_potential, "Plain shortest paths (no potential field)");
  cmd->add_flag("--no-margin", opts->no_margin,
                "Do not keep d0 from obstacles as a rule (the potential alone)");
  cmd->add_option("--unknown", opts->unknown, "Unknown cells: free, cost (default) or blocked")
      ->check(CLI::IsMember({"free", "cost", "blocked"}));
  cmd->add_option("--png", opts->png, "Draw the map and the path (figure 11 style)");
  cmd->add_flag("--json", opts->json, "Print JSON");
  cmd->callback([opts] { run_plan(*opts); });
}

}  // namespace stereowalk::cli
