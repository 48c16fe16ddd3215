// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/nav/nav_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <opencv2/core.hpp>

#include "stereowalk/io/io_error.hpp"
#include "stereowalk/scene/noise.hpp"

namespace stereowalk::nav {

namespace {

Eigen::Vector2d point(const cv::FileNode& n, const std::filesystem::path& path,
                      const std::string& key) {
  if (!n.isSeq() || n.size() != 2 || (!n[0].isReal() && !n[0].isInt()))
    throw io::IoError(path, "'" + key + "' must be [x, y] in metres");
  return {static_cast<double>(n[0]), static_cast<double>(n[1])};
}

double number(const cv::FileNode& n, const std::filesystem::path& path, const std::string& key,
              std::optional<double> fallback = std::nullopt) {
  if (n.empty()) {
    if (fallback) return *fallback;
    throw io::IoError(path, "missing key '" + key + "'");
  }
  if (!n.isReal() && !n.isInt()) throw io::IoError(path, "'" + key + "' is not a number");
  const double v = static_cast<double>(n);
  if (!std::isfinite(v)) throw io::IoError(path, "'" + key + "' is not finite");
  return v;
}

scene::Texture texture(const cv::FileNode& n, const std::filesystem::path& path,
                       const std::string& where) {
  const std::string name = n["texture"].empty() ? "speckle" : static_cast<std::string>(n["texture"]);
  const auto seed = static_cast<std::uint64_t>(number(n["seed"], path, where + ".seed", 1.0));
  if (name == "carpet") return scene::Carpet{seed};
  if (name == "speckle") return scene::Speckle{seed};
  if (name == "wood") return scene::Wood{seed};
  if (name == "checker") return scene::Checker{};
  if (name == "stripes") return scene::Stripes{};
  if (name == "white") return scene::WhiteSheet{};
  throw io::IoError(path, where + ": unknown texture '" + name +
                              "' (carpet, speckle, wood, checker, stripes, white)");
}

}  // namespace

NavWorld read_nav_world(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw io::IoError(path, "no such file");
  cv::FileStorage fs;
  try {
    if (!fs.open(path.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
      throw io::IoError(path, "cannot be read as YAML");
  } catch (const cv::Exception& e) {
    throw io::IoError(path, std::string("not a FileStorage YAML file: ") + e.what());
  }
  NavWorld w;
  w.name = fs["name"].empty() ? path.stem().string() : static_cast<std::string>(fs["name"]);
  w.start = point(fs["start"], path, "start");
  w.goal = point(fs["goal"], path, "goal");
  w.start_yaw = number(fs["start_yaw"], path, "start_yaw", 0.0);
  w.goal_radius = number(fs["goal_radius"], path, "goal_radius", 0.12);
  if (!(w.goal_radius > 0)) throw io::IoError(path, "'goal_radius' must be positive");
  if (!fs["floor"].empty()) w.world.floor = texture(fs["floor"], path, "floor");
  int i = 0;
  for (const cv::FileNode& n : fs["walls"]) {
    const std::string where = "walls[" + std::to_string(i++) + "]";
    // (One at a time, so that the first bad key is the one named.)
    const Eigen::Vector2d from = point(n["from"], path, where + ".from");
    const Eigen::Vector2d to = point(n["to"], path, where + ".to");
    const double height = number(n["height"], path, where + ".height");
    const double thickness = number(n["thickness"], path, where + ".thickness");
    if (!(height > 0) || !(thickness > 0) || (to - from).norm() <= 0)
      throw io::IoError(path, where + ": height, thickness and length must be positive");
    w.world.boxes.push_back(
        scene::make_wall(from, to, height, thickness, texture(n, path, where)));
  }
  i = 0;
  for (const cv::FileNode& n : fs["boxes"]) {
    const std::string where = "boxes[" + std::to_string(i++) + "]";
    const Eigen::Vector2d c = point(n["centre"], path, where + ".centre");
    const cv::FileNode size = n["size"];
    if (!size.isSeq() || size.size() != 3)
      throw io::IoError(path, where + ".size must be [x, y, z] in metres");
    const Eigen::Vector3d s(static_cast<double>(size[0]), static_cast<double>(size[1]),
                            static_cast<double>(size[2]));
    if (!(s.minCoeff() > 0)) throw io::IoError(path, where + ".size must be positive");
    const double yaw = number(n["yaw"], path, where + ".yaw", 0.0);
    w.world.boxes.push_back({{c.x(), c.y(), 0.5 * s.z()}, s, yaw, texture(n, path, where)});
  }
  return w;
}

NavWorld random_nav_world(std::uint64_t seed) {
  const auto u = [&](int k) {
    return scene::noise::to_unit(scene::noise::hash(scene::noise::mix(seed), 91, k));
  };
  NavWorld w;
  w.name = "random-" + std::to_string(seed);
  w.world.floor = scene::Carpet{seed};
  const double length = 2.5 + u(0);
  w.start = {0.0, 0.0};
  w.goal = {length, -0.4 + 0.8 * u(1)};
  w.start_yaw = std::atan2(w.goal.y(), w.goal.x());
  w.goal_radius = 0.2;  // 3 m and more of walking: the odometry drifts by up to about 0.15 m
  const int boxes = 4 + static_cast<int>(u(2) * 5);
  for (int b = 0, k = 10; b < boxes; ++b, k += 10) {
    const Eigen::Vector3d size(0.1 + 0.3 * u(k), 0.1 + 0.3 * u(k + 1), 0.05 + 0.5 * u(k + 2));
    Eigen::Vector2d c(0.5 + (length - 0.8) * u(k + 3), -0.8 + 1.6 * u(k + 4));
    scene::World one;
    one.boxes.push_back({{c.x(), c.y(), 0.5 * size.z()}, size, std::numbers::pi * u(k + 5),
                         scene::Speckle{seed * 31 + static_cast<std::uint64_t>(b)}});
    // Keep the start and the goal free, with room to turn.
    if (clearance(one, w.start) < 0.3 || clearance(one, w.goal) < 0.3) continue;
    w.world.boxes.push_back(one.boxes.front());
  }
  w.world.boxes.push_back(scene::make_wall({length + 1.0, -3.0}, {length + 1.0, 3.0}, 1.2, 0.1,
                                           scene::Speckle{seed + 1000}));
  return w;
}

NavWorld load_nav_world(const std::string& name_or_path, std::uint64_t seed,
                        const std::filesystem::path& config_dir) {
  if (name_or_path == "random") return random_nav_world(seed);
  const std::filesystem::path builtin = config_dir / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos) {
    if (!std::filesystem::exists(builtin))
      throw io::IoError(builtin, "no world '" + name_or_path + "' (a name in " +
                                     config_dir.string() + ", 'random', or a file)");
    return read_nav_world(builtin);
  }
  return read_nav_world(name_or_path);
}

mapping::GridMap true_world_map(const NavWorld& w, double cell,
                                const std::vector<Eigen::Vector2d>& around, double inflate) {
  Eigen::Vector2d lo = w.start.cwiseMin(w.goal), hi = w.start.cwiseMax(w.goal);
  for (const Eigen::Vector2d& p : around) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo -= Eigen::Vector2d(1.0, 1.0);  // room to walk around everything
  hi += Eigen::Vector2d(1.0, 1.0);
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell));
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell));
  mapping::GridMap map(width, height, cell, 0.0f);
  map.origin = lo;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (clearance(w.world, map.centre_of(x, y)) <= inflate) map.at(x, y) = 1.0f;
  return map;
}

double clearance(const scene::World& world, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const scene::Box& b : world.boxes) {
    // In the box's frame (yaw only): the distance to its footprint rectangle.
    const Eigen::Vector2d d = p - b.centre.head<2>();
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    const Eigen::Vector2d outside =
        (local.cwiseAbs() - 0.5 * b.size.head<2>()).cwiseMax(Eigen::Vector2d::Zero());
    best = std::min(best, outside.norm());
  }
  return best;
}

}  // namespace stereowalk::nav
