// SPDX-License-Identifier: Apache-2.0
// perception::drop_edge_bands: exactly the near side's band at a depth edge goes, nothing on a
// smooth surface, in any of the four directions.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "stereowalk/perception/edge_filter.hpp"

#include "../common/test_seed.hpp"

namespace {

namespace geometry = stereowalk::geometry;
namespace perception = stereowalk::perception;

// A frontal scene: disparity d_near where near(u, v), else d_far; every pixel has a point.
template <typename Near>
std::vector<geometry::CameraPoint> scene(const geometry::StereoCamera& c, double d_near,
                                         double d_far, Near near) {
  std::vector<geometry::CameraPoint> points;
  for (int v = 0; v < c.image_height; ++v)
    for (int u = 0; u < c.image_width; ++u) {
      const double d = near(u, v) ? d_near : d_far;
      points.push_back({c.back_project(u, v, d).cast<float>(), 200,
                        static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)});
    }
  return points;
}

TEST(EdgeFilter, DropsTheNearSidesBandOnly) {
  geometry::StereoCamera c;
  c.image_width = 40;
  c.image_height = 30;
  c.cx = 20;
  c.cy = 15;
  // A near square u in [10, 30), v in [8, 22) in front of a far wall.
  const auto near = [](int u, int v) { return u >= 10 && u < 30 && v >= 8 && v < 22; };
  const auto points = scene(c, 20.0, 10.0, near);
  perception::EdgeFilterSettings s;
  s.radius = 3;
  const auto kept = perception::drop_edge_bands(points, c, s);
  std::vector<int> kept_at(static_cast<std::size_t>(c.image_width * c.image_height), 0);
  for (const auto& p : kept) kept_at[static_cast<std::size_t>(p.v * c.image_width + p.u)] = 1;
  for (int v = 0; v < c.image_height; ++v)
    for (int u = 0; u < c.image_width; ++u) {
      // A near pixel goes when a far one lies within 3 px along its row or column.
      const bool in_band = near(u, v) && (u < 13 || u >= 27 || v < 11 || v >= 19);
      EXPECT_EQ(kept_at[static_cast<std::size_t>(v * c.image_width + u)], in_band ? 0 : 1)
          << u << "," << v;
    }
}

TEST(EdgeFilter, KeepsASmoothSlope) {
  geometry::StereoCamera c;
  // The floor's disparity grows by 0.1 px a row: a drop of 0.4 px within the radius is no edge.
  std::vector<geometry::CameraPoint> points;
  for (int v = 0; v < c.image_height; ++v)
    for (int u = 0; u < c.image_width; ++u)
      points.push_back({c.back_project(u, v, 5.0 + 0.1 * v).cast<float>(), 200,
                        static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)});
  EXPECT_EQ(perception::drop_edge_bands(points, c).size(), points.size());
}

// Against the definition, pixel by pixel, on random frames: patches of random depth, holes
// (pixels without a point) and every radius from 1 to 5.
TEST(EdgeFilter, MatchesTheDefinitionOnRandomFrames) {
  std::mt19937_64 rng(stereowalk::test::test_seed(5));
  geometry::StereoCamera c;
  c.image_width = 48;
  c.image_height = 36;
  c.cx = 24;
  c.cy = 18;
  for (int trial = 0; trial < 40; ++trial) {
    perception::EdgeFilterSettings s;
    s.radius = 1 + trial % 5;
    s.jump = 0.5 + 0.1 * static_cast<double>(rng() % 10);
    std::vector<float> d(static_cast<std::size_t>(c.image_width * c.image_height), 0.0f);
    std::vector<geometry::CameraPoint> points;
    for (int v = 0; v < c.image_height; ++v)
      for (int u = 0; u < c.image_width; ++u) {
        if (rng() % 7 == 0) continue;  // a hole
        // Blocks of 6 x 6 at one of a few depths, plus noise.
        const double base = 4.0 + 3.0 * static_cast<double>(((u / 6) * 7 + (v / 6) * 3 + trial) % 5);
        const double disparity = base + 0.01 * static_cast<double>(rng() % 50);
        points.push_back({c.back_project(u, v, disparity).cast<float>(), 200,
                          static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)});
        d[static_cast<std::size_t>(v * c.image_width + u)] =
            static_cast<float>(c.fx * c.baseline) / points.back().position.z();
      }
    std::vector<char> want;
    for (const auto& p : points) {
      const float limit = d[static_cast<std::size_t>(p.v * c.image_width + p.u)] -
                          static_cast<float>(s.jump);
      bool near_edge = false;
      for (int k = -s.radius; k <= s.radius; ++k) {
        if (k == 0) continue;
        const int us[2] = {p.u + k, p.u}, vs[2] = {p.v, p.v + k};
        for (int j = 0; j < 2; ++j) {
          if (us[j] < 0 || us[j] >= c.image_width || vs[j] < 0 || vs[j] >= c.image_height) continue;
          const float x = d[static_cast<std::size_t>(vs[j] * c.image_width + us[j])];
          near_edge |= x > 0.0f && x < limit;
        }
      }
      want.push_back(near_edge ? 0 : 1);
    }
    const auto kept = perception::drop_edge_bands(points, c, s);
    std::size_t next = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const bool was_kept = next < kept.size() && kept[next].u == points[i].u &&
                            kept[next].v == points[i].v;
      EXPECT_EQ(was_kept ? 1 : 0, want[i])
          << "trial " << trial << ", pixel " << points[i].u << "," << points[i].v;
      next += was_kept;
    }
    EXPECT_EQ(next, kept.size());
  }
}

// A refused frame leaves nothing behind for the next one.
TEST(EdgeFilter, ARefusedFrameLeavesNoTrace) {
  const geometry::StereoCamera c;
  perception::EdgeFilter filter(c);
  const std::vector<geometry::CameraPoint> bad{
      {c.back_project(100, 100, 40).cast<float>(), 1, 100, 100}, {{0, 0, 1}, 1, 400, 0}};
  EXPECT_THROW(filter.apply(bad, *std::make_unique<std::vector<geometry::CameraPoint>>()),
               std::invalid_argument);
  const std::vector<geometry::CameraPoint> good{
      {c.back_project(101, 100, 5).cast<float>(), 1, 101, 100}};
  std::vector<geometry::CameraPoint> kept;
  filter.apply(good, kept);
  EXPECT_EQ(kept.size(), 1u);
}

TEST(EdgeFilter, RefusesBadArguments) {
  const geometry::StereoCamera c;
  perception::EdgeFilterSettings s;
  s.radius = 0;
  EXPECT_THROW(perception::drop_edge_bands({}, c, s), std::invalid_argument);
  s = {};
  s.jump = 0;
  EXPECT_THROW(perception::drop_edge_bands({}, c, s), std::invalid_argument);
  const std::vector<geometry::CameraPoint> outside{{{0, 0, 1}, 1, 400, 10}};
  EXPECT_THROW(perception::drop_edge_bands(outside, c), std::invalid_argument);
}

}  // namespace
