// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/scenes.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace stereowalk::scene {

namespace {

constexpr std::array<std::string_view, 4> kSceneNames{"default", "carpet", "sheet", "stripes"};

// A box standing on the floor at (x, y).
Box standing_box(double x, double y, const Eigen::Vector3d& size, double yaw, Texture texture) {
  return Box{{x, y, 0.5 * size.z()}, size, yaw, std::move(texture)};
}

World default_scene() {
  World world;
  world.floor = Carpet{7};
  // An A3 sheet in the lower left of the view (figure 4): texture-less, low reliability.
  world.decals.push_back({{0.42, 0.24}, {0.42, 0.297}, 0.2, WhiteSheet{}});
  // A striped panel on the right at ~1 m: period ~11 px, ambiguous for block matching.
  world.boxes.push_back(standing_box(1.0, -0.25, {0.03, 0.35, 0.45}, 0.0, Stripes{0.05}));
  world.boxes.push_back(standing_box(0.85, 0.5, {0.25, 0.3, 0.3}, 0.35, Wood{3}));
  world.boxes.push_back(standing_box(1.5, 0.15, {0.35, 0.4, 0.5}, -0.3, Speckle{5}));
  world.boxes.push_back(standing_box(1.8, -1.0, {0.4, 0.4, 0.6}, 0.5, Checker{0.06}));
  // Back wall, its face at 2.5 m.
  world.boxes.push_back(make_wall({2.55, 4.0}, {2.55, -4.0}, 1.5, 0.1,
                                  Speckle{11, 150.0, 45.0, 0.03}));
  return world;
}

World sheet_scene() {
  World world;
  world.floor = Carpet{7};
  world.decals.push_back({{1.5, 0.0}, {2.8, 3.4}, 0.0, WhiteSheet{}});
  return world;
}

// Uniform random numbers from the raw engine output: std:: distributions are not specified
// bit for bit, and a seed must give the same scene everywhere.
class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(engine_() >> 11) * 0x1.0p-53);
  }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  std::uint64_t seed() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

Texture random_surface_texture(SceneRandom& r) {
  switch (r.integer(0, 6)) {
    case 0: return Wood{r.seed(), r.uniform(110, 180), r.uniform(0.008, 0.03)};
    case 1: return Speckle{r.seed(), r.uniform(90, 160), r.uniform(40, 80), r.uniform(0.004, 0.03)};
    case 2: return Checker{r.uniform(0.02, 0.08), r.uniform(30, 80), r.uniform(160, 220)};
    case 3: return Stripes{r.uniform(0.02, 0.07), r.uniform(30, 70), r.uniform(170, 220), 0.5};
    case 4: return Carpet{r.seed(), r.uniform(60, 140), r.uniform(0.8, 1.5)};
    case 5: return WhiteSheet{r.uniform(180, 240)};
    default: return Speckle{r.seed(), r.uniform(60, 120), r.uniform(30, 60), r.uniform(0.01, 0.05)};
  }
}

Texture random_floor_texture(SceneRandom& r) {
  const double pick = r.uniform(0, 1);
  if (pick < 0.6) return Carpet{r.seed(), r.uniform(55, 90), r.uniform(0.8, 1.3)};
  if (pick < 0.8) return Speckle{r.seed(), r.uniform(80, 140), r.uniform(30, 60), r.uniform(0.004, 0.012)};
  return Wood{r.seed(), r.uniform(110, 170), r.uniform(0.01, 0.03)};
}

}  // namespace

World make_stripes_scene(double period, double distance) {
  if (!(period > 0.0) || !(distance > 0.05))
    throw std::invalid_argument("make_stripes_scene: need period > 0 and distance > 0.05 m");
  World world;
  world.floor = Carpet{7};
  constexpr double kThickness = 0.02;
  world.boxes.push_back(standing_box(distance + 0.5 * kThickness, 0.0, {kThickness, 4.0, 1.2},
                                     0.0, Stripes{period}));
  return world;
}

World make_scene(std::string_view name) {
  if (name == "default") return default_scene();
  if (name == "carpet") {
    World world;
    world.floor = Carpet{7};
    return world;
  }
  if (name == "sheet") return sheet_scene();
  if (name == "stripes") return make_stripes_scene();
  std::string known;
  for (const std::string_view n : kSceneNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown scene '" + std::string(name) + "' (known: " + known + ")");
}

std::span<const std::string_view> scene_names() { return kSceneNames; }

World make_random_scene(std::uint64_t seed) {
  SceneRandom r(seed);
  World world;
  world.floor = random_floor_texture(r);

  // The default head sees about +-40 degrees; keep objects inside +-34.
  constexpr double kMaxBearing = 0.6;
  const int decals = r.integer(0, 2);
  for (int i = 0; i < decals; ++i) {
    const double range = r.uniform(0.3, 1.5);
    const double bearing = r.uniform(-kMaxBearing, kMaxBearing);
    Texture texture = r.uniform(0, 1) < 0.5 ? Texture{WhiteSheet{}} : random_surface_texture(r);
    world.decals.push_back({{range * std::cos(bearing), range * std::sin(bearing)},
                            {r.uniform(0.1, 0.6), r.uniform(0.1, 0.6)},
                            r.uniform(-std::numbers::pi, std::numbers::pi),
                            std::move(texture)});
  }

  const int boxes = r.integer(2, 6);
  for (int i = 0; i < boxes; ++i) {
    const Eigen::Vector3d size(r.uniform(0.08, 0.5), r.uniform(0.08, 0.5), r.uniform(0.05, 0.7));
    // Range of the nearest point, 0.4 .. 2.5 m; the centre lies behind it.
    const double range = r.uniform(0.4, 2.5 - 0.5 * size.head<2>().norm());
    const double centre_range = range + 0.5 * size.head<2>().norm();
    const double bearing = r.uniform(-kMaxBearing, kMaxBearing);
    const double yaw = r.uniform(-std::numbers::pi, std::numbers::pi);
    world.boxes.push_back(standing_box(centre_range * std::cos(bearing),
                                       centre_range * std::sin(bearing), size, yaw,
                                       random_surface_texture(r)));
  }

  if (r.uniform(0, 1) < 0.5) {
    const double range = r.uniform(2.5, 3.5);
    const double yaw = r.uniform(-0.3, 0.3);
    const Eigen::Vector2d centre(range, 0.0);
    const Eigen::Vector2d along(-std::sin(yaw), std::cos(yaw));
    world.boxes.push_back(make_wall(centre + 5.0 * along, centre - 5.0 * along, 1.5, 0.1,
                                    random_surface_texture(r)));
  }
  return world;
}

}  // namespace stereowalk::scene
