// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/planning/head_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace stereowalk::planning {

namespace {

double wrap(double a) {  // to (-pi, pi]
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a <= 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

}  // namespace

Gaze choose_gaze(const mapping::GridMap& map, std::span<const std::uint32_t> last_update,
                 std::uint32_t now, const Eigen::Vector2d& robot, double heading,
                 std::span<const Eigen::Vector2i> path, const HeadMotionSettings& s) {
  if (last_update.size() != map.occupancy.size())
    throw std::invalid_argument("choose_gaze: last_update is not the map's size");
  if (!(map.resolution > 0) || !(s.stale_frames > 0) || !(s.min_tilt <= s.max_tilt) ||
      !(s.min_range >= 0 && s.min_range <= s.max_range) || !(s.max_pan >= 0))
    throw std::invalid_argument(
        "choose_gaze: needs a positive resolution and stale_frames, min_tilt <= max_tilt, "
        "0 <= min_range <= max_range, max_pan >= 0");
  // What a cell offers: 1 when unknown, rising from 0 toward 1 with the frames since it was seen.
  const auto interest = [&](int x, int y) {
    const std::uint32_t t = last_update[map.index(x, y)];
    if (t == 0 || map.unknown(x, y)) return 1.0;
    const double age = static_cast<double>(now >= t ? now - t : 0);
    return age / (age + s.stale_frames);
  };
  const auto visible = [&](const Eigen::Vector2d& p, double* bearing, double* range) {
    const Eigen::Vector2d d = p - robot;
    *range = d.norm();
    *bearing = wrap(std::atan2(d.y(), d.x()) - heading);
    return *range >= s.min_range && *range <= s.max_range && std::abs(*bearing) <= s.max_pan;
  };
  // The path ahead, or without one a line along the heading.
  std::vector<Eigen::Vector2i> ahead(path.begin(), path.end());
  if (ahead.empty())
    for (double r = s.min_range; r <= s.max_range; r += map.resolution)
      ahead.push_back(
          map.cell_of(robot + r * Eigen::Vector2d(std::cos(heading), std::sin(heading))));
  const int corridor = static_cast<int>(std::ceil(s.corridor / map.resolution));
  Gaze best;
  best.score = -1;
  double best_range = 0;
  for (const Eigen::Vector2i& c : ahead) {
    double bearing = 0, range = 0;
    if (!visible(map.centre_of(c.x(), c.y()), &bearing, &range)) continue;
    // The cell's interest with its corridor's: the head should see a stretch, not a dot.
    double score = 0;
    for (int oy = -corridor; oy <= corridor; ++oy)
      for (int ox = -corridor; ox <= corridor; ++ox)
        if (map.contains(c.x() + ox, c.y() + oy)) score += interest(c.x() + ox, c.y() + oy);
    // Ties go to the nearer cell: it is reached first.
    if (score > best.score + 1e-9) {
      best.score = score;
      best.target = c;
      best.pan = bearing;
      best_range = range;
    }
  }
  if (best.score < 0) {  // nothing of the path in view: look along the heading, mid range
    best.score = 0;
    best.pan = 0;
    best_range = 0.5 * (s.min_range + s.max_range);
    best.target = map.cell_of(robot + best_range * Eigen::Vector2d(std::cos(heading),
                                                                   std::sin(heading)));
  }
  best.pan = std::clamp(best.pan, -s.max_pan, s.max_pan);
  best.tilt = std::clamp(std::atan2(s.camera_height, best_range), s.min_tilt, s.max_tilt);
  return best;
}

}  // namespace stereowalk::planning
