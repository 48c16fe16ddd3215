// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "scene_test_util.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::scene {
namespace {

using test::test_seed;

TEST(Scenes, NamedScenesExistAndUnknownNamesListTheKnownOnes) {
  ASSERT_EQ(scene_names().size(), 4U);
  for (const std::string_view name : scene_names()) EXPECT_NO_THROW(make_scene(name)) << name;
  try {
    make_scene("kitchen");
    FAIL() << "no exception for an unknown scene";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("kitchen"), std::string::npos) << message;
    for (const std::string_view name : scene_names())
      EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(Scenes, DefaultSceneLooksLikeFigureFour) {
  const World world = make_scene("default");
  EXPECT_TRUE(std::holds_alternative<Carpet>(world.floor));
  ASSERT_FALSE(world.decals.empty());
  EXPECT_TRUE(std::holds_alternative<WhiteSheet>(world.decals[0].texture));
  int striped = 0;
  for (const Box& b : world.boxes) striped += std::holds_alternative<Stripes>(b.texture);
  EXPECT_EQ(striped, 1);

  // The sheet lies in the lower left quarter of the image.
  const CameraRig rig = make_head_rig();
  const RayCaster caster(world);
  int sheet_pixels = 0;
  int sheet_lower_left = 0;
  for (int y = 0; y < rig.height; y += 2)
    for (int x = 0; x < rig.width; x += 2) {
      const auto hit = test::surface_at(caster, rig, x, y);
      if (!hit || hit->kind != SurfaceHit::Kind::Decal || hit->index != 0) continue;
      ++sheet_pixels;
      sheet_lower_left += x < rig.width / 2 && y > rig.height / 2;
    }
  EXPECT_GT(sheet_pixels, 1000);
  EXPECT_GT(sheet_lower_left, 0.8 * sheet_pixels);
}

TEST(Scenes, RandomScenesAreInViewWithDisparitiesInRange) {
  const std::uint64_t first = test_seed(1000);
  const CameraRig rig = make_head_rig();
  const Eigen::Isometry3d left_from_world = rig.world_from_left.inverse();
  SensorModel sensor;
  sensor.supersample = 1;
  for (std::uint64_t seed = first; seed < first + 6; ++seed) {
    SCOPED_TRACE("scene seed " + std::to_string(seed));
    const World world = make_random_scene(seed);
    EXPECT_FALSE(std::holds_alternative<WhiteSheet>(world.floor));
    EXPECT_FALSE(std::holds_alternative<Stripes>(world.floor));
    ASSERT_GE(world.boxes.size(), 2U);
    for (const Box& box : world.boxes) {
      const double range = box.centre.head<2>().norm();
      if (box.size.x() > 5.0) continue;  // a back wall
      EXPECT_GE(range, 0.4);
      EXPECT_LE(range, 2.5 + 1e-9);
      const Eigen::Vector3d c = left_from_world * box.centre;
      ASSERT_GT(c.z(), 0.0);
      const Eigen::Vector2d px = project(rig, c);
      EXPECT_GE(px.x(), 0.0);
      EXPECT_LT(px.x(), rig.width);
    }
    const RenderedPair pair = render(world, rig, sensor, seed);
    int finite = 0;
    for (std::size_t i = 0; i < pair.gt_disparity.size(); ++i) {
      const float d = pair.gt_disparity.data()[i];
      if (!std::isfinite(d)) continue;
      ++finite;
      ASSERT_GT(d, 0.0f);
      ASSERT_LE(d, 63.0f);
    }
    EXPECT_GT(finite, static_cast<int>(pair.gt_disparity.size() * 8 / 10));
  }
}

TEST(Scenes, RandomScenesDependOnlyOnTheirSeed) {
  const std::uint64_t seed = test_seed(77);
  const World a = make_random_scene(seed);
  const World b = make_random_scene(seed);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].centre, b.boxes[i].centre);
    EXPECT_EQ(a.boxes[i].size, b.boxes[i].size);
    EXPECT_EQ(a.boxes[i].yaw, b.boxes[i].yaw);
  }
  const World c = make_random_scene(seed + 1);
  EXPECT_TRUE(c.boxes.size() != a.boxes.size() || c.boxes[0].centre != a.boxes[0].centre);
}

}  // namespace
}  // namespace stereowalk::scene
