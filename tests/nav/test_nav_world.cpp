// SPDX-License-Identifier: Apache-2.0
// World files and random worlds of the navigation loop, and the true clearance its collision
// metric rests on.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "stereowalk/io/io_error.hpp"
#include "stereowalk/nav/nav_world.hpp"
#include "test_seed.hpp"

namespace nav = stereowalk::nav;
namespace fs = std::filesystem;

namespace {

const fs::path kWorlds = fs::path(STEREOWALK_SOURCE_DIR) / "configs" / "worlds";

// The error message of reading a world file with these contents.
std::string error_of(const std::string& contents) {
  const fs::path path = fs::temp_directory_path() /
                        ("stereowalk_world_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(path);
    out << "%YAML:1.0\n---\n" << contents;
  }
  std::string message;
  try {
    nav::read_nav_world(path);
  } catch (const stereowalk::io::IoError& e) {
    message = e.what();
  }
  fs::remove(path);
  return message;
}

}  // namespace

TEST(NavWorld, BuiltInWorldsLoad) {
  for (const char* name : {"robodex", "home_living", "home_kitchen"}) {
    const nav::NavWorld w = nav::load_nav_world(name, 1, kWorlds);
    EXPECT_EQ(w.name, name);
    EXPECT_GE(w.world.boxes.size(), 4u) << name;
    // Start and goal stand on free floor, with room for the robot.
    EXPECT_GT(nav::clearance(w.world, w.start), 0.15) << name;
    EXPECT_GT(nav::clearance(w.world, w.goal), 0.15) << name;
  }
  // The stage of figure 10: 2 m x 1 m, from the left end to the right end.
  const nav::NavWorld robodex = nav::load_nav_world("robodex", 1, kWorlds);
  EXPECT_NEAR((robodex.goal - robodex.start).norm(), 1.6, 0.05);
}

TEST(NavWorld, BadFilesNameTheProblem) {
  EXPECT_NE(error_of("goal: [1, 0]\n").find("'start'"), std::string::npos);
  EXPECT_NE(error_of("start: [0, 0]\ngoal: [1]\n").find("'goal'"), std::string::npos);
  EXPECT_NE(error_of("start: [0, 0]\ngoal: [1, 0]\ngoal_radius: -1\n").find("goal_radius"),
            std::string::npos);
  EXPECT_NE(error_of("start: [0, 0]\ngoal: [1, 0]\nboxes:\n  - { centre: [1, 1], size: [1, 1] }\n")
                .find("boxes[0].size"),
            std::string::npos);
  EXPECT_NE(error_of("start: [0, 0]\ngoal: [1, 0]\nboxes:\n  - { centre: [1, 1], size: [1, 1, 1], "
                     "texture: marble }\n")
                .find("unknown texture 'marble'"),
            std::string::npos);
  EXPECT_NE(error_of("start: [0, 0]\ngoal: [1, 0]\nwalls:\n  - { from: [0, 0], to: [1, 0] }\n")
                .find("walls[0].height"),
            std::string::npos);
  EXPECT_THROW(nav::load_nav_world("no_such_world", 1, kWorlds), stereowalk::io::IoError);
  EXPECT_THROW(nav::load_nav_world("/no/such/file.yaml", 1, kWorlds), stereowalk::io::IoError);
}

TEST(NavWorld, RandomWorldsFollowTheirSeed) {
  const nav::NavWorld a = nav::random_nav_world(5), b = nav::random_nav_world(5),
                      c = nav::random_nav_world(6);
  ASSERT_EQ(a.world.boxes.size(), b.world.boxes.size());
  for (std::size_t i = 0; i < a.world.boxes.size(); ++i)
    EXPECT_EQ(a.world.boxes[i].centre, b.world.boxes[i].centre);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_NE(a.goal, c.goal);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const nav::NavWorld w = nav::random_nav_world(seed);
    EXPECT_GE(nav::clearance(w.world, w.start), 0.3) << "seed " << seed;
    EXPECT_GE(nav::clearance(w.world, w.goal), 0.3) << "seed " << seed;
  }
}

// The clearance of a point to the boxes' footprints against sampling each footprint densely.
TEST(NavWorld, ClearanceAgainstSampledFootprints) {
  std::mt19937_64 rng(stereowalk::test::test_seed(3));
  const nav::NavWorld w = nav::load_nav_world("robodex", 1, kWorlds);
  std::uniform_real_distribution<double> ux(-0.3, 2.3), uy(-0.3, 1.3);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    double best = std::numeric_limits<double>::infinity();
    bool inside = false;
    for (const auto& b : w.world.boxes) {
      const double c = std::cos(b.yaw), s = std::sin(b.yaw);
      const Eigen::Vector2d d = p - b.centre.head<2>();
      const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      inside |= std::abs(local.x()) <= 0.5 * b.size.x() && std::abs(local.y()) <= 0.5 * b.size.y();
      constexpr int kSamples = 400;
      for (int i = 0; i <= kSamples; ++i) {
        const double t = static_cast<double>(i) / kSamples - 0.5;
        for (const Eigen::Vector2d& q :
             {Eigen::Vector2d(t * b.size.x(), -0.5 * b.size.y()),
              Eigen::Vector2d(t * b.size.x(), 0.5 * b.size.y()),
              Eigen::Vector2d(-0.5 * b.size.x(), t * b.size.y()),
              Eigen::Vector2d(0.5 * b.size.x(), t * b.size.y())})
          best = std::min(best, (q - local).norm());
      }
    }
    const double expected = inside ? 0.0 : best;
    EXPECT_NEAR(nav::clearance(w.world, p), expected, 0.004) << p.transpose();
  }
}
