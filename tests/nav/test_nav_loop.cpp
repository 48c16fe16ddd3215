// SPDX-License-Identifier: Apache-2.0
// The closed navigation loop on small worlds: it reaches a goal past an obstacle without a
// collision, ends a walk to a walled-in goal as unreachable, and runs the same on the RTL as on
// the model engine.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "stereowalk/nav/nav_loop.hpp"
#include "stereowalk/scene/real_cameras.hpp"
#include "stereowalk/nav/nav_world.hpp"
#include "stereowalk/scene/world.hpp"

namespace nav = stereowalk::nav;
namespace robot = stereowalk::robot;
namespace scene = stereowalk::scene;

namespace {

// Open floor, the goal 1 m ahead, a box half in the way.
nav::NavWorld box_in_the_way() {
  nav::NavWorld w;
  w.name = "box_in_the_way";
  w.world.floor = scene::Carpet{3};
  w.start = {0.0, 0.0};
  w.goal = {1.0, 0.0};
  w.world.boxes.push_back({{0.5, 0.08, 0.15}, {0.2, 0.2, 0.3}, 0.3, scene::Speckle{4}});
  w.world.boxes.push_back(scene::make_wall({2.2, -2.0}, {2.2, 2.0}, 1.0, 0.1, scene::Speckle{5}));
  return w;
}

nav::NavSettings fast_settings() {
  nav::NavSettings s;
  s.supersample = 1;  // the loop's decisions, not the images' finish
  return s;
}

nav::NavMetrics run(nav::NavRun& r) {
  while (r.advance()) {
  }
  return r.metrics();
}

}  // namespace

// A target behind the robot: it turns one way until it faces it, not left and right by turns
// as the heading error wraps around pi (which left a robot stepping on the spot for minutes).
TEST(StepToward, TurnsOneWayTowardATargetBehind) {
  const robot::StepLimits limits;
  for (const double side : {1e-3, -1e-3}) {  // just left or just right of straight behind
    Eigen::Vector3d pose(0.0, 0.0, 0.0);
    const Eigen::Vector2d target(-0.5, side);
    double last_turn = 0.0, turned = 0.0;
    int steps = 0;
    for (; steps < 30; ++steps) {
      const auto step = nav::step_toward(pose, target, last_turn);
      ASSERT_TRUE(step.has_value());
      if (step->forward > 0) break;  // facing it: walking
      const double turn = std::clamp(step->turn, -limits.max_turn, limits.max_turn);
      if (steps > 0) {
        EXPECT_GT(turn * last_turn, 0.0) << "step " << steps << " turned back";
      }
      pose.z() += turn;
      turned += turn;
      last_turn = turn;
    }
    EXPECT_LT(steps, 12) << "side " << side;  // pi / 0.35 = 9 turning steps
    EXPECT_NEAR(std::abs(turned), std::numbers::pi, 0.35);
  }
  // Facing the target: forward, no sideways on the way; sideways on the last 10 cm.
  const auto ahead = nav::step_toward({0, 0, 0}, {0.3, 0.02}, 0.0);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_GT(ahead->forward, 0.0);
  EXPECT_EQ(ahead->sideways, 0.0);
  const auto near = nav::step_toward({0, 0, 0}, {0.06, 0.01}, 0.0);
  ASSERT_TRUE(near.has_value());
  EXPECT_DOUBLE_EQ(near->sideways, 0.01);
  EXPECT_FALSE(nav::step_toward({0.3, 0.02, 0.0}, {0.3, 0.02}, 0.0).has_value());  // there
}

// The built-in worlds leave the robot a way keeping its safety radius (the planner's
// robot_radius) in the true world: their goals are the robot's to reach.
TEST(NavWorlds, BuiltInWorldsAreReachableKeepingTheRobotRadius) {
  for (const char* name : {"robodex", "home_living", "home_kitchen"}) {
    const nav::NavRun r(nav::load_nav_world(name, 1,
                                            std::filesystem::path(STEREOWALK_SOURCE_DIR) /
                                                "configs" / "worlds"),
                        nav::NavSettings{});
    EXPECT_TRUE(r.metrics().reachable) << name;
    EXPECT_GT(r.metrics().shortest_length, 0.0) << name;
  }
}

// Settings that could not work are refused before the board is built.
TEST(NavLoop, RefusesSettingsThatCannotWork) {
  nav::NavSettings s;
  s.view_references = 0;
  EXPECT_THROW((nav::NavRun{box_in_the_way(), s}), std::invalid_argument);
  s = {};
  s.view_registration_gap = 0;
  EXPECT_THROW((nav::NavRun{box_in_the_way(), s}), std::invalid_argument);
  s = {};
  s.max_steps = 0;
  EXPECT_THROW((nav::NavRun{box_in_the_way(), s}), std::invalid_argument);
}

TEST(NavLoop, ReachesAGoalPastABoxWithoutCollision) {
  nav::NavSettings s = fast_settings();
  s.max_steps = 80;
  nav::NavRun r(box_in_the_way(), s);
  const nav::NavMetrics m = run(r);
  std::cout << "status " << m.status << ", " << m.steps << " steps, walked " << m.walked_length
            << " m (shortest " << m.shortest_length << " m), closest " << m.min_clearance
            << " m, " << m.view_corrections << " of " << m.view_registrations
            << " landings registered (turn RMS " << m.view_yaw_error_rms * 180 / std::numbers::pi
            << " deg off the truth), estimate off by " << m.estimate_error << " m\n";
  EXPECT_EQ(m.status, "arrived");
  EXPECT_TRUE(m.reached);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.min_clearance, 0.0);
  // The shortest path grazes the box with the body; the robot keeps its radius (0.18 m) and
  // margin (0.2 m) around it where there is room: on a 1 m walk a detour of up to half a metre.
  EXPECT_LT(m.walked_length, 1.8 * m.shortest_length);
  EXPECT_EQ(m.frames_misnumbered, 0u);
  EXPECT_GT(m.frames_processed, m.frames * 9 / 10);  // a few lost to the robot's drops only
  // Each landing's slip is measured from the views before and after it where they see depth
  // edges (the default). Here only the box's two edges are in view: of 23 landings 8 were
  // registered, 0.40 degree RMS off the truth: hardly better than the slip's own sigma (0.5
  // degree), against 0.12-0.33 in random worlds 1-6 (tests/perception: 0.10 on rendered scenes).
  EXPECT_EQ(m.pose_corrections, 0u);  // no registration against the map
  EXPECT_GT(m.view_corrections, m.view_registrations / 4);
  EXPECT_LT(m.view_yaw_error_rms, 0.7 * std::numbers::pi / 180);
  // The trajectory holds every frame; truth and estimate stay close (the slip the joints do not
  // see: 0.1 m after 1.5 m measured on odometry alone).
  ASSERT_EQ(r.trajectory().size(), m.frames);
  EXPECT_LT((r.trajectory().back().truth - r.trajectory().back().estimate).head<2>().norm(),
            0.02 + 0.1 * m.walked_length);
}

// Open floor, the goal 1 m away 50 degrees to the left: the robot turns toward it and walks
// there without swinging past its bearing. Its joint samples reach the host a frame or two after
// a step lands; a step chosen from the pose before that turned the robot another 20 degrees past
// the path, and back, step after step (a weave of +-23 degrees measured in random world 12).
// The same walk filmed by the simulator's real cameras (distorted raw images, the right one
// turned and offset), rectified on the FPGA through the grid of their true calibration,
// uploaded over the serial link at boot: the host, on the rectified geometry, still reaches
// the goal without touching the box.
TEST(NavLoop, RawCamerasRectifiedOnTheFpgaReachTheGoal) {
  nav::NavSettings s = fast_settings();
  s.max_steps = 80;
  scene::CameraRig rig;
  rig.real = scene::RealCameras{};
  s.calibrated_camera = scene::true_calibration(rig);
  nav::NavRun r(box_in_the_way(), s);
  const nav::NavMetrics m = run(r);
  std::cout << "status " << m.status << ", " << m.steps << " steps, walked " << m.walked_length
            << " m (shortest " << m.shortest_length << " m), closest " << m.min_clearance
            << " m, estimate off by " << m.estimate_error << " m\n";
  EXPECT_EQ(m.status, "arrived");
  EXPECT_TRUE(m.reached);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_LT(m.walked_length, 1.8 * m.shortest_length);
  EXPECT_EQ(m.frames_misnumbered, 0u);
}

TEST(NavLoop, TurnsTowardTheGoalWithoutOvershooting) {
  nav::NavWorld w;
  w.name = "open_floor";
  w.world.floor = scene::Carpet{7};
  w.start = {0.0, 0.0};
  const double bearing = 50.0 * std::numbers::pi / 180.0;
  w.goal = {std::cos(bearing), std::sin(bearing)};
  w.world.boxes.push_back(scene::make_wall({2.0, -2.0}, {2.0, 2.0}, 1.0, 0.1, scene::Speckle{8}));
  nav::NavSettings s = fast_settings();
  s.max_steps = 60;
  nav::NavRun r(w, s);
  const nav::NavMetrics m = run(r);
  double most = -1.0, least = 1.0;  // the true heading's swing about the bearing, after the turn
  bool turned = false;
  for (const nav::TrajectoryPoint& p : r.trajectory()) {
    const double off = std::remainder(p.truth.z() - bearing, 2 * std::numbers::pi);
    turned = turned || off > -0.1;
    if (turned && (p.truth.head<2>() - w.goal).norm() > 0.15) {  // (the last steps go sideways)
      most = std::max(most, off);
      least = std::min(least, off);
    }
  }
  std::cout << "status " << m.status << ", " << m.steps << " steps, walked " << m.walked_length
            << " m of " << m.shortest_length << ", heading " << least * 180 / std::numbers::pi
            << " .. " << most * 180 / std::numbers::pi << " degrees about the goal's bearing\n";
  EXPECT_TRUE(m.reached);
  EXPECT_TRUE(turned);
  // The slip (0.5 degree a step) and the path's corrections; past by 15 degrees with the bug.
  EXPECT_LT(most, 0.1);
  EXPECT_GT(least, -0.1);
  EXPECT_LT(m.walked_length, 1.15 * m.shortest_length);
}

TEST(NavLoop, AWalledInGoalEndsUnreachable) {
  nav::NavWorld w = box_in_the_way();
  w.world.boxes.clear();
  // A closed pen of 0.4 m walls around the goal.
  for (const auto& [a, b] : {std::pair{Eigen::Vector2d(0.7, -0.3), Eigen::Vector2d(1.3, -0.3)},
                             std::pair{Eigen::Vector2d(1.3, -0.3), Eigen::Vector2d(1.3, 0.3)},
                             std::pair{Eigen::Vector2d(1.3, 0.3), Eigen::Vector2d(0.7, 0.3)},
                             std::pair{Eigen::Vector2d(0.7, 0.3), Eigen::Vector2d(0.7, -0.3)}})
    w.world.boxes.push_back(scene::make_wall(a, b, 0.4, 0.05, scene::Speckle{9}));
  nav::NavSettings s = fast_settings();
  s.max_steps = 150;
  nav::NavRun r(w, s);
  const nav::NavMetrics m = run(r);
  std::cout << "status " << m.status << " after " << m.steps << " steps, " << m.frames
            << " frames\n";
  EXPECT_EQ(m.status, "unreachable");
  EXPECT_FALSE(m.reached);
  // It searched before giving up: stood and looked, then turned in place all around. The
  // largest turn one way over any stretch of the walk (the walk to the pen may have turned the
  // other way before the search).
  double turned = 0.0, least = 0.0, most = 0.0, widest = 0.0;
  for (std::size_t i = 1; i < r.trajectory().size(); ++i) {
    turned += std::remainder(r.trajectory()[i].estimate.z() - r.trajectory()[i - 1].estimate.z(),
                             2 * std::numbers::pi);
    least = std::min(least, turned);
    most = std::max(most, turned);
    widest = std::max({widest, turned - least, most - turned});
  }
  std::cout << "turned " << widest << " rad one way\n";
  EXPECT_GT(widest, 0.9 * s.give_up_turn);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.shortest_length, 0.0);  // the truth agrees: no path
}

#ifdef STEREOWALK_TEST_RTL
// The same walk on the Verilated RTL and on the model engine: every frame bit-identical (the
// board checks each RTL frame against the model), hence the same decisions and trajectory.
TEST(NavLoop, RtlAndModelWalkTheSameWay) {
  constexpr int kFrames = 40;
  std::vector<nav::TrajectoryPoint> model, rtl;
  for (const nav::Engine engine : {nav::Engine::kModel, nav::Engine::kRtl}) {
    nav::NavSettings s = fast_settings();
    s.engine = engine;
    nav::NavRun r(box_in_the_way(), s);
    for (int f = 0; f < kFrames && r.advance(); ++f) {
    }
    (engine == nav::Engine::kModel ? model : rtl) = r.trajectory();
    EXPECT_EQ(r.head_stats().frames_mismatched, 0u);
    EXPECT_EQ(r.head_stats().frames, static_cast<std::uint64_t>(kFrames));
  }
  ASSERT_EQ(model.size(), rtl.size());
  for (std::size_t i = 0; i < model.size(); ++i) {
    EXPECT_EQ(model[i].truth, rtl[i].truth) << "frame " << i;
    EXPECT_EQ(model[i].estimate, rtl[i].estimate) << "frame " << i;
    EXPECT_EQ(model[i].head_pan, rtl[i].head_pan) << "frame " << i;
  }
  EXPECT_NE(model.back().truth, model.front().truth);  // it did walk
}
#endif
