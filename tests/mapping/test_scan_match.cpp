// SPDX-License-Identifier: Apache-2.0
// Registration against the grid: a frame seen from a pose off by a known turn and shift is laid
// back onto the mapped walls (randomized errors, seed printed); a frame of bare floor, of
// obstacles the map does not hold, or already in place corrects nothing; bad settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "../common/test_seed.hpp"
#include "stereowalk/mapping/occupancy_grid.hpp"
#include "stereowalk/mapping/scan_match.hpp"

namespace {

namespace mapping = stereowalk::mapping;
using stereowalk::perception::FloorPoint;
using stereowalk::perception::PointClass;

// Two walls in the robot-centred frame, the camera's floor frame taken as the grid's
// (grid_from_floor = identity): one across the view at x = 1.2 m, one along it at y = 0.72 m,
// points every centimetre at three heights. Both run through cell centres (the robot starts in
// the middle of its cell, 2 cm from its corner): a wall is mapped as the cells it crosses, so
// the map knows where it is to within a cell, and one through a cell's border would be matched
// half a cell off.
std::vector<Eigen::Vector2d> wall_points() {
  std::vector<Eigen::Vector2d> p;
  for (double y = -0.8; y <= 0.7; y += 0.01) p.emplace_back(1.2, y);
  for (double x = 0.2; x <= 1.18; x += 0.01) p.emplace_back(x, 0.72);
  return p;
}

std::vector<FloorPoint> as_points(const std::vector<Eigen::Vector2d>& xy, PointClass c) {
  std::vector<FloorPoint> out;
  for (const Eigen::Vector2d& p : xy)
    for (const float z : {0.05f, 0.15f, 0.25f})
      out.push_back({Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), z), c});
  return out;
}

mapping::OccupancyGrid mapped_walls() {
  mapping::OccupancyGrid grid;
  const std::vector<FloorPoint> points = as_points(wall_points(), PointClass::kObstacle);
  for (std::uint32_t frame = 1; frame <= 10; ++frame)
    grid.update(points, Eigen::Isometry2d::Identity(), frame);
  return grid;
}

// The walls as a camera sees them from a pose off by (yaw, shift): the match must find the
// correction p' = R(yaw) p + shift that takes them back.
std::vector<FloorPoint> seen_off_by(double yaw, const Eigen::Vector2d& shift) {
  std::vector<Eigen::Vector2d> seen;
  const Eigen::Rotation2Dd r(yaw);
  for (const Eigen::Vector2d& p : wall_points()) seen.push_back(r.inverse() * (p - shift));
  return as_points(seen, PointClass::kObstacle);
}

// The largest distance between a wall point and where the correction puts it when seen off by
// (yaw, shift).
double worst_residual(const mapping::ScanMatch& m, double yaw, const Eigen::Vector2d& shift) {
  double worst = 0.0;
  const Eigen::Rotation2Dd off(yaw), back(m.yaw);
  for (const Eigen::Vector2d& p : wall_points())
    worst = std::max(worst, (back * (off.inverse() * (p - shift)) + m.shift - p).norm());
  return worst;
}

mapping::ScanMatchSettings with_shift() {
  mapping::ScanMatchSettings s;
  s.max_shift = 0.02;
  return s;
}

TEST(ScanMatch, RecoversAKnownTurnAndShift) {
  const mapping::OccupancyGrid grid = mapped_walls();
  mapping::ScanMatcher matcher(with_shift());
  const auto& s = matcher.settings();
  std::mt19937_64 rng(stereowalk::test::test_seed(7));
  // Errors of either sign, large enough to beat min_gain (a smaller one is left alone).
  std::uniform_real_distribution<double> size(0.3, 0.8);
  std::bernoulli_distribution negative(0.5);
  const auto draw = [&](double range) { return (negative(rng) ? -range : range) * size(rng); };
  for (int trial = 0; trial < 20; ++trial) {
    const double true_yaw = draw(s.max_yaw);
    const Eigen::Vector2d true_shift(draw(s.max_shift), draw(s.max_shift));
    const mapping::ScanMatch m =
        matcher.match(grid, seen_off_by(true_yaw, true_shift), Eigen::Isometry2d::Identity());
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " yaw " << true_yaw << " shift "
                                      << true_shift.transpose());
    ASSERT_TRUE(m.accepted) << m.score << " vs " << m.uncorrected_score;
    EXPECT_LE(m.points, s.max_points);  // every k-th point
    EXPECT_GT(m.points, s.max_points / 2);
    EXPECT_GT(m.score, m.uncorrected_score);
    // What matters: every point back within a quarter of a 4 cm cell of where it belongs. (The
    // turn alone is known to a few tenths of a degree only: on a 4 cm grid, a turn of the wall
    // along the view is nearly made up by a shift across it.)
    EXPECT_LT(worst_residual(m, true_yaw, true_shift), 0.01);
    EXPECT_NEAR(m.yaw, true_yaw, 0.006);
  }
}

TEST(ScanMatch, FloorInFrontHoldsAFaceWhereItWasMapped) {
  // A box face across the view at x = 1.0 m mapped 12 cm deep (far views' depth noise; nothing
  // behind a face clears it), its front cells seen as floor in every other frame (so held less
  // surely than the cells behind), the floor in front of it mapped free. A frame from the true
  // pose sees the face and the floor up to it: the face's points alone fit better deeper in the
  // blob, and slide in (the pose would creep toward the box); the floor in front holds them.
  mapping::OccupancyGrid grid;
  std::vector<Eigen::Vector2d> blob, face, floor;
  for (double y = -0.4; y <= 0.4; y += 0.01) {
    for (double x = 1.04; x <= 1.12; x += 0.01) blob.emplace_back(x, y);
    face.emplace_back(1.0, y);
    for (double x = 0.4; x <= 0.97; x += 0.01) floor.emplace_back(x, y);
  }
  const std::vector<FloorPoint> free = as_points(floor, PointClass::kFloor);
  for (std::uint32_t frame = 1; frame <= 10; ++frame) {
    std::vector<FloorPoint> mapped = as_points(blob, PointClass::kObstacle);
    const std::vector<FloorPoint> front =
        as_points(face, frame % 2 ? PointClass::kObstacle : PointClass::kFloor);
    mapped.insert(mapped.end(), front.begin(), front.end());
    mapped.insert(mapped.end(), free.begin(), free.end());
    grid.update(mapped, Eigen::Isometry2d::Identity(), frame);
  }
  std::vector<FloorPoint> seen = as_points(face, PointClass::kObstacle);
  seen.insert(seen.end(), free.begin(), free.end());

  mapping::ScanMatchSettings faces_only = with_shift();
  faces_only.floor_weight = 0.0;
  const mapping::ScanMatch slid =
      mapping::ScanMatcher(faces_only).match(grid, seen, Eigen::Isometry2d::Identity());
  EXPECT_TRUE(slid.accepted);
  EXPECT_GT(slid.shift.x(), 0.01);  // into the blob

  const mapping::ScanMatch held =
      mapping::ScanMatcher(with_shift()).match(grid, seen, Eigen::Isometry2d::Identity());
  EXPECT_FALSE(held.accepted) << "shift " << held.shift.transpose() << " yaw " << held.yaw;
  EXPECT_LE(std::abs(held.shift.x()), 0.005);
}

TEST(ScanMatch, TheTurnAloneByDefault) {
  const mapping::OccupancyGrid grid = mapped_walls();
  const mapping::ScanMatchSettings settings;
  EXPECT_EQ(settings.max_shift, 0.0);
  mapping::ScanMatcher matcher(settings);
  const mapping::ScanMatch m =
      matcher.match(grid, seen_off_by(0.01, Eigen::Vector2d::Zero()), Eigen::Isometry2d::Identity());
  ASSERT_TRUE(m.accepted);
  EXPECT_NEAR(m.yaw, 0.01, 1.5 * settings.yaw_step);
  EXPECT_EQ(m.shift, Eigen::Vector2d::Zero());
  EXPECT_LT(worst_residual(m, 0.01, Eigen::Vector2d::Zero()), 0.005);
}

TEST(ScanMatch, AFrameInPlaceCorrectsNothing) {
  const mapping::OccupancyGrid grid = mapped_walls();
  mapping::ScanMatcher matcher;
  const mapping::ScanMatch m =
      matcher.match(grid, seen_off_by(0.0, Eigen::Vector2d::Zero()), Eigen::Isometry2d::Identity());
  EXPECT_FALSE(m.accepted);
  EXPECT_NEAR(m.yaw, 0.0, 1.5 * matcher.settings().yaw_step);
}

TEST(ScanMatch, NothingToRegisterAgainst) {
  mapping::ScanMatcher matcher;
  // An empty map.
  mapping::OccupancyGrid empty;
  EXPECT_FALSE(matcher.match(empty, seen_off_by(0.01, {0.01, 0.0}), Eigen::Isometry2d::Identity())
                   .accepted);
  // Obstacles the map does not hold: a wall 0.3 m nearer than the mapped one, and off the side.
  const mapping::OccupancyGrid grid = mapped_walls();
  std::vector<Eigen::Vector2d> elsewhere;
  for (double y = -0.6; y <= 0.6; y += 0.01) elsewhere.emplace_back(0.62, y);
  EXPECT_FALSE(matcher.match(grid, as_points(elsewhere, PointClass::kObstacle),
                             Eigen::Isometry2d::Identity())
                   .accepted);
  // Bare floor: no obstacle points at all.
  const mapping::ScanMatch floor = matcher.match(
      grid, as_points(wall_points(), PointClass::kFloor), Eigen::Isometry2d::Identity());
  EXPECT_FALSE(floor.accepted);
  EXPECT_EQ(floor.points, 0);
  // Too few obstacle points, and points beyond max_range.
  const std::vector<Eigen::Vector2d> walls = wall_points();
  const std::vector<Eigen::Vector2d> few(walls.begin(), walls.begin() + 5);
  EXPECT_FALSE(
      matcher.match(grid, as_points(few, PointClass::kObstacle), Eigen::Isometry2d::Identity())
          .accepted);
  std::vector<Eigen::Vector2d> far;
  for (double y = -0.6; y <= 0.6; y += 0.01) far.emplace_back(1.62, y);
  EXPECT_EQ(matcher.match(grid, as_points(far, PointClass::kObstacle), Eigen::Isometry2d::Identity())
                .points,
            0);
}

TEST(ScanMatch, TheFloorFrameIsTaken) {
  // The same walls seen by a camera turned by 90 degrees and standing 0.3 m to the side: in its
  // floor frame, the points differ; grid_from_floor brings them back.
  const mapping::OccupancyGrid grid = mapped_walls();
  Eigen::Isometry2d grid_from_floor = Eigen::Isometry2d::Identity();
  grid_from_floor.linear() = Eigen::Rotation2Dd(std::numbers::pi / 2).toRotationMatrix();
  grid_from_floor.translation() = Eigen::Vector2d(0.0, 0.3);
  std::vector<Eigen::Vector2d> in_floor;
  const Eigen::Rotation2Dd off(0.008);
  for (const Eigen::Vector2d& p : wall_points())
    in_floor.push_back(grid_from_floor.inverse() * (off.inverse() * p));
  mapping::ScanMatcher matcher(with_shift());
  const mapping::ScanMatch m =
      matcher.match(grid, as_points(in_floor, PointClass::kObstacle), grid_from_floor);
  ASSERT_TRUE(m.accepted);
  EXPECT_LT(worst_residual(m, 0.008, Eigen::Vector2d::Zero()), 0.01);
  Eigen::Isometry2d bad = grid_from_floor;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(matcher.match(grid, as_points(in_floor, PointClass::kObstacle), bad),
               std::invalid_argument);
}

TEST(ScanMatch, AnOlderMapUnderTheRobotWhereItIsNow) {
  // reference_every 10: the field is the grid as it was at the first of every ten calls, placed
  // under the robot by its position: after a walk of 0.3 m (whole cells and a part), the walls
  // seen from there and turned by 0.6 degree are registered against the field of before.
  mapping::OccupancyGrid grid = mapped_walls();
  mapping::ScanMatchSettings settings;
  settings.reference_every = 10;
  mapping::ScanMatcher matcher(settings);
  const mapping::ScanMatch first =
      matcher.match(grid, seen_off_by(0.0, Eigen::Vector2d::Zero()), Eigen::Isometry2d::Identity());
  EXPECT_FALSE(first.accepted);
  const Eigen::Vector2d walked(0.3, 0.05);
  grid.move(walked.x(), walked.y(), 0.0);
  // The grid itself now holds a third wall, 0.5 m ahead, which the older field does not know.
  std::vector<Eigen::Vector2d> third;
  for (double y = -0.6; y <= 0.6; y += 0.01) third.emplace_back(0.5, y);
  for (std::uint32_t frame = 11; frame <= 20; ++frame)
    grid.update(as_points(third, PointClass::kObstacle), Eigen::Isometry2d::Identity(), frame);

  const double yaw = 0.0105;
  std::vector<Eigen::Vector2d> seen;  // the two walls, from the robot's new position, turned
  const Eigen::Rotation2Dd r(yaw);
  for (const Eigen::Vector2d& p : wall_points()) seen.push_back(r.inverse() * (p - walked));
  const mapping::ScanMatch later = matcher.match(grid, as_points(seen, PointClass::kObstacle),
                                                 Eigen::Isometry2d::Identity(), walked);
  ASSERT_TRUE(later.accepted);
  EXPECT_NEAR(later.yaw, yaw, 1.5 * settings.yaw_step);

  // The third wall: in the grid, not yet in the field (its points lie on nothing mapped) ...
  std::vector<Eigen::Vector2d> third_seen;
  for (const Eigen::Vector2d& p : third) third_seen.push_back(r.inverse() * p);
  const mapping::ScanMatch unknown = matcher.match(
      grid, as_points(third_seen, PointClass::kObstacle), Eigen::Isometry2d::Identity(), walked);
  EXPECT_FALSE(unknown.accepted);
  EXPECT_LT(unknown.uncorrected_score, 0.1);
  // ... and a matcher rebuilding its field every call knows it.
  mapping::ScanMatchSettings rebuild;
  rebuild.reference_every = 1;
  mapping::ScanMatcher every_call(rebuild);
  const mapping::ScanMatch known = every_call.match(
      grid, as_points(third_seen, PointClass::kObstacle), Eigen::Isometry2d::Identity(), walked);
  EXPECT_GT(known.score, 1.0);
}

TEST(ScanMatch, RefusesSettingsThatCannotWork) {
  const auto with = [](auto&& change) {
    mapping::ScanMatchSettings s;
    change(s);
    return s;
  };
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.yaw_step = 0; })), std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.shift_step = -1; })),
               std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.max_yaw = -0.1; })),
               std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.max_range = 0; })),
               std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.min_points = 0; })),
               std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.max_points = s.min_points - 1; })),
               std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.min_gain = -0.1; })),
               std::invalid_argument);
  EXPECT_THROW(mapping::ScanMatcher(with([](auto& s) { s.reference_every = 0; })),
               std::invalid_argument);
}

}  // namespace
