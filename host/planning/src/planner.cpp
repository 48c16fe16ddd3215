// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/planning/planner.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace stereowalk::planning {

namespace {

constexpr float kSqrt2 = std::numbers::sqrt2_v<float>;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The 8 moves: orthogonal first, then diagonal.
constexpr int kMoves[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};

void check_map(const mapping::GridMap& map) {
  if (map.width <= 0 || map.height <= 0)
    throw std::invalid_argument("planner: the map has no cells");
  if (map.occupancy.size() != static_cast<std::size_t>(map.width) * map.height)
    throw std::invalid_argument("planner: the map's occupancy does not match its size");
  if (!(map.resolution > 0)) throw std::invalid_argument("planner: resolution must be positive");
}

float octile(int dx, int dy) {
  const int ax = std::abs(dx), ay = std::abs(dy);
  return static_cast<float>(std::max(ax, ay) - std::min(ax, ay)) +
         kSqrt2 * static_cast<float>(std::min(ax, ay));
}

}  // namespace

const char* plan_status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kFoundInsideMargin: return "found_inside_margin";
    case PlanStatus::kStartBlocked: return "start_blocked";
    case PlanStatus::kGoalBlocked: return "goal_blocked";
    case PlanStatus::kUnreachable: return "unreachable";
  }
  return "?";
}

std::optional<std::string> PlannerSettings::check() const {
  // (Bounded so that the search's float arithmetic stays finite.)
  if (!(alpha >= 0 && alpha <= 1e6)) return "alpha must be within 0..1e6";
  if (!(d0 > 0) || !std::isfinite(d0)) return "d0 must be positive (metres)";
  if (!(potential_radius >= 0) || !std::isfinite(potential_radius))
    return "potential_radius must be >= 0 (metres)";
  if (!(potential_gain >= 0 && potential_gain <= 1e6))
    return "potential_gain must be within 0..1e6";
  if (!(obstacle_threshold > 0 && obstacle_threshold <= 1))
    return "obstacle_threshold must be in (0, 1]";
  if (!(unknown_occupancy >= 0 && unknown_occupancy <= 1))
    return "unknown_occupancy must be in [0, 1]";
  if (!(robot_radius >= 0 && robot_radius <= 1e3)) return "robot_radius must be within 0..1e3 m";
  return std::nullopt;
}

std::vector<std::uint8_t> blocked_cells(const mapping::GridMap& map,
                                        const PlannerSettings& settings) {
  std::vector<std::uint8_t> blocked(map.occupancy.size(), 0);
  const auto threshold = static_cast<float>(settings.obstacle_threshold);
  for (std::size_t i = 0; i < blocked.size(); ++i) {
    const float p = map.occupancy[i];
    // Anything not in 0..1 (kUnknown, or NaN from a broken source) counts as unknown.
    blocked[i] = !(p >= 0.0f) ? settings.unknown == UnknownCells::kBlocked : p >= threshold;
  }
  return blocked;
}

std::vector<float> clearance_field(const mapping::GridMap& map,
                                   const std::vector<std::uint8_t>& blocked, double cap) {
  check_map(map);
  if (blocked.size() != map.occupancy.size())
    throw std::invalid_argument("planner: the blocked mask is not the map's size");
  const int w = map.width, h = map.height;
  std::vector<float> clearance(blocked.size(), static_cast<float>(cap));
  const int r = static_cast<int>(
      std::min<double>(std::ceil(cap / map.resolution), std::max(w, h)));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!blocked[map.index(x, y)]) continue;
      clearance[map.index(x, y)] = 0.0f;
      // The nearest blocked cell of a free cell is one with a free 4-neighbour: the inside of a
      // blocked region need not stamp its surroundings.
      const bool edge = (x > 0 && !blocked[map.index(x - 1, y)]) ||
                        (x + 1 < w && !blocked[map.index(x + 1, y)]) ||
                        (y > 0 && !blocked[map.index(x, y - 1)]) ||
                        (y + 1 < h && !blocked[map.index(x, y + 1)]);
      if (!edge) continue;
      for (int oy = std::max(-r, -y); oy <= std::min(r, h - 1 - y); ++oy)
        for (int ox = std::max(-r, -x); ox <= std::min(r, w - 1 - x); ++ox) {
          const auto d = static_cast<float>(map.resolution * std::hypot(ox, oy));
          float& c = clearance[map.index(x + ox, y + oy)];
          c = std::min(c, d);
        }
    }
  return clearance;
}

std::vector<float> potential_field(const mapping::GridMap& map, const PlannerSettings& settings) {
  check_map(map);
  const int w = map.width, h = map.height;
  // The occupancy each cell contributes with.
  std::vector<float> p(map.occupancy.size());
  const auto threshold = static_cast<float>(settings.obstacle_threshold);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float o = map.occupancy[i];
    if (!(o >= 0.0f))
      p[i] = settings.unknown == UnknownCells::kFree      ? 0.0f
             : settings.unknown == UnknownCells::kBlocked ? 1.0f
                                                          : static_cast<float>(
                                                                settings.unknown_occupancy);
    else
      p[i] = o >= threshold ? 1.0f : o;
  }
  // U(n) = max over offsets within the radius of w(offset) * P(n + offset), one offset at a
  // time over whole rows (vectorizes).
  std::vector<float> u(p);  // offset 0: w = 1
  const int r = static_cast<int>(std::min<double>(
      std::floor(settings.potential_radius / map.resolution), std::max(w, h)));
  for (int oy = -r; oy <= r; ++oy)
    for (int ox = -r; ox <= r; ++ox) {
      if (ox == 0 && oy == 0) continue;
      const double d = map.resolution * std::hypot(ox, oy);
      if (d > settings.potential_radius) continue;
      const auto weight = static_cast<float>(settings.d0 / std::max(d, settings.d0));
      const int x0 = std::max(0, -ox), x1 = std::min(w, w - ox);
      for (int y = std::max(0, -oy); y < std::min(h, h - oy); ++y) {
        float* dst = u.data() + static_cast<std::size_t>(y) * w;
        const float* src = p.data() + static_cast<std::size_t>(y + oy) * w + ox;
        for (int x = x0; x < x1; ++x) dst[x] = std::max(dst[x], weight * src[x]);
      }
    }
  return u;
}

void commit_to_path(const mapping::GridMap& map, const std::vector<Eigen::Vector2i>& path,
                    double corridor, double cost, std::vector<float>& potential) {
  if (potential.size() != map.occupancy.size())
    throw std::invalid_argument("commit_to_path: potential has another size than the map");
  if (!(corridor >= 0) || !std::isfinite(corridor) || !(cost >= 0) || !std::isfinite(cost))
    throw std::invalid_argument("commit_to_path: corridor and cost must be finite and >= 0");
  if (path.empty() || cost == 0) return;
  std::vector<std::uint8_t> near(potential.size(), 0);
  const int r = static_cast<int>(std::floor(corridor / map.resolution + 1e-9));
  const double r2 = (corridor / map.resolution) * (corridor / map.resolution) + 1e-9;
  for (const Eigen::Vector2i& c : path)
    for (int oy = -r; oy <= r; ++oy)
      for (int ox = -r; ox <= r; ++ox)
        if (ox * ox + oy * oy <= r2 && map.contains(c.x() + ox, c.y() + oy))
          near[map.index(c.x() + ox, c.y() + oy)] = 1;
  for (std::size_t i = 0; i < potential.size(); ++i)
    if (!near[i]) potential[i] += static_cast<float>(cost);
}

std::vector<Eigen::Vector2i> cells_on_segment(const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
  // Supercover traversal between the cell centres: at an exact corner both side cells count.
  std::vector<Eigen::Vector2i> cells{a};
  const int dx = b.x() - a.x(), dy = b.y() - a.y();
  const int nx = std::abs(dx), ny = std::abs(dy);
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  Eigen::Vector2i p = a;
  for (int ix = 0, iy = 0; ix < nx || iy < ny;) {
    const long decision = static_cast<long>(1 + 2 * ix) * ny - static_cast<long>(1 + 2 * iy) * nx;
    if (decision == 0) {
      cells.emplace_back(p.x() + sx, p.y());
      cells.emplace_back(p.x(), p.y() + sy);
      p += Eigen::Vector2i(sx, sy);
      ++ix;
      ++iy;
    } else if (decision < 0) {
      p.x() += sx;
      ++ix;
    } else {
      p.y() += sy;
      ++iy;
    }
    cells.push_back(p);
  }
  return cells;
}

Planner::Planner(PlannerSettings settings) : settings_(settings) {
  if (const auto problem = settings_.check()) throw std::invalid_argument("planner: " + *problem);
}

PlanResult Planner::plan(const mapping::GridMap& map, const Eigen::Vector2i& start,
                         const Eigen::Vector2i& goal) {
  check_map(map);
  const std::vector<float> potential = settings_.use_potential
                                           ? potential_field(map, settings_)
                                           : std::vector<float>(map.occupancy.size(), 0.0f);
  return plan(map, potential, start, goal);
}

PlanResult Planner::plan(const mapping::GridMap& map, const std::vector<float>& potential,
                         const Eigen::Vector2i& start, const Eigen::Vector2i& goal) {
  check_map(map);
  if (potential.size() != map.occupancy.size())
    throw std::invalid_argument("planner: the potential field is not the map's size");
  for (const float u : potential)
    if (!(u >= 0.0f && u <= 1e6f))
      throw std::invalid_argument("planner: the potential field must be finite and >= 0");
  const std::vector<std::uint8_t> blocked = blocked_cells(map, settings_);
  if (!map.contains(start.x(), start.y()) || blocked[map.index(start.x(), start.y())]) {
    PlanResult r;
    r.status = PlanStatus::kStartBlocked;
    r.end = start;
    return r;
  }
  // The cells a path may use when it keeps `keep` metres from every blocked cell: the start
  // and the goal may stand closer, and leave (reach) their spot through cells within `keep` of
  // it that are no closer to an obstacle than they are.
  const double keep_most = std::max(settings_.keep_margin ? settings_.d0 : 0.0,
                                    settings_.robot_radius);
  const std::vector<float> clearance =
      keep_most > 0 ? clearance_field(map, blocked, keep_most) : std::vector<float>{};
  const auto passable = [&](double keep, bool strictly_away) {
    std::vector<std::uint8_t> mask = blocked;
    if (!(keep > 0)) return mask;
    const auto k = static_cast<float>(keep);
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] |= clearance[i] < k;
    const auto open_around = [&](const Eigen::Vector2i& c) {
      if (!map.contains(c.x(), c.y()) || blocked[map.index(c.x(), c.y())]) return;
      const float own = clearance[map.index(c.x(), c.y())];
      if (own >= k) return;
      const int r = static_cast<int>(std::min<double>(std::ceil(keep / map.resolution),
                                                      std::max(map.width, map.height)));
      const double r2 = (keep / map.resolution) * (keep / map.resolution);
      for (int oy = -r; oy <= r; ++oy)
        for (int ox = -r; ox <= r; ++ox) {
          const int x = c.x() + ox, y = c.y() + oy;
          if (!map.contains(x, y) || static_cast<double>(ox) * ox + static_cast<double>(oy) * oy > r2)
            continue;
          const std::size_t i = map.index(x, y);
          if (!blocked[i] && (strictly_away ? clearance[i] > own : clearance[i] >= own))
            mask[i] = 0;
        }
    };
    open_around(start);
    open_around(goal);
    mask[map.index(start.x(), start.y())] = 0;
    if (map.contains(goal.x(), goal.y()) && !blocked[map.index(goal.x(), goal.y())])
      mask[map.index(goal.x(), goal.y())] = 0;
    return mask;
  };
  // A search with `keep`: first leaving the start's (reaching the goal's) spot only through
  // cells farther from obstacles than it is (the way out, not along the obstacle), then, where
  // that finds nothing (a spot no farther cell borders), through cells as far.
  const auto search_keeping = [&](double keep, std::size_t& expanded) {
    std::vector<std::uint8_t> mask = passable(keep, true);
    PlanResult r = search(map, potential, mask, start, goal);
    expanded += r.expanded;
    if (r.status != PlanStatus::kFound && keep > 0) {
      mask = passable(keep, false);
      r = search(map, potential, mask, start, goal);
      expanded += r.expanded;
    }
    r.expanded = expanded;
    return std::pair{std::move(r), std::move(mask)};
  };
  PlanResult result;
  std::vector<std::uint8_t> used;
  std::size_t expanded = 0;
  bool found = false;
  if (settings_.keep_margin && settings_.d0 > settings_.robot_radius) {
    std::tie(result, used) = search_keeping(settings_.d0, expanded);
    found = result.status == PlanStatus::kFound;
  }
  if (!found) {
    std::tie(result, used) = search_keeping(settings_.robot_radius, expanded);
    if (result.status == PlanStatus::kFound && settings_.keep_margin &&
        settings_.d0 > settings_.robot_radius)
      result.status = PlanStatus::kFoundInsideMargin;
  }
  result.waypoints = settings_.shortcuts ? shortcut(map, potential, used, result.cells)
                                         : result.cells;
  for (std::size_t i = 1; i < result.waypoints.size(); ++i)
    result.waypoint_length +=
        map.resolution * (result.waypoints[i] - result.waypoints[i - 1]).cast<double>().norm();
  return result;
}

PlanResult Planner::search(const mapping::GridMap& map, const std::vector<float>& potential,
                           const std::vector<std::uint8_t>& blocked, const Eigen::Vector2i& start,
                           const Eigen::Vector2i& goal) {
  const int w = map.width, h = map.height;
  const std::size_t n = map.occupancy.size();
  if (g_.size() != n) {
    g_.assign(n, 0.0f);
    parent_.assign(n, -1);
    visit_.assign(n, 0);
    closed_.assign(n, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped: clear the marks
    std::fill(visit_.begin(), visit_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    epoch_ = 1;
  }
  PlanResult result;
  result.goal_outside = !map.contains(goal.x(), goal.y());
  const bool goal_blocked = !result.goal_outside && blocked[map.index(goal.x(), goal.y())];
  const auto alpha = static_cast<float>(settings_.alpha);
  const auto gain = settings_.use_potential ? static_cast<float>(settings_.potential_gain) : 0.0f;
  // Every step into the grid costs at least its length plus gain * (the least potential of a
  // passable cell): the octile distance plus that much per step still underestimates, and is
  // consistent, but leads the search far straighter than the distance alone when the whole
  // map has some potential (seen floor is never certain). Toward a goal off the grid the last
  // stretch is straight and free of potential: the Euclidean distance alone.
  float least_potential = kInfinity;
  if (gain > 0)
    for (std::size_t i = 0; i < n; ++i)
      if (!blocked[i]) least_potential = std::min(least_potential, potential[i]);
  const float per_step = gain > 0 && std::isfinite(least_potential) ? gain * least_potential : 0;
  const auto heuristic = [&](int x, int y) {
    // (In 64 bits: a goal far off the grid must not overflow.)
    const auto difference = [](int a, int b) {
      return static_cast<int>(
          std::clamp<std::int64_t>(std::int64_t{a} - b, -(1 << 30), 1 << 30));
    };
    const int dx = difference(goal.x(), x), dy = difference(goal.y(), y);
    return result.goal_outside
               ? std::hypot(static_cast<float>(dx), static_cast<float>(dy))
               : octile(dx, dy) +
                     per_step * static_cast<float>(std::max(std::abs(dx), std::abs(dy)));
  };
  // The open list orders by f, ties to the larger g (deeper first), as one integer: the bits of
  // a non-negative float order as the float does.
  const auto key_of = [](float f, float g) {
    return static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(f)) << 32 |
           (0xffffffffu - std::bit_cast<std::uint32_t>(g));
  };
  const auto heap_less = [](const Open& a, const Open& b) { return a.key > b.key; };
  heap_.clear();
  const auto s = static_cast<std::int32_t>(map.index(start.x(), start.y()));
  g_[s] = 0.0f;
  parent_[s] = -1;
  visit_[s] = epoch_;
  heap_.push_back({key_of(alpha * heuristic(start.x(), start.y()), 0.0f), 0.0f, s});

  std::int32_t reached = -1;            // the goal, or the border cell toward an outside goal
  float best_outside = kInfinity;       // g + straight remainder through the best border cell
  std::int32_t nearest = s;             // closed cell nearest the goal (for a partial path)
  float nearest_h = heuristic(start.x(), start.y());
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), heap_less);
    const Open top = heap_.back();
    heap_.pop_back();
    if (closed_[top.cell] == epoch_ || top.g > g_[top.cell]) continue;  // stale entry
    const float top_f = std::bit_cast<float>(static_cast<std::uint32_t>(top.key >> 32));
    if (result.goal_outside && top_f >= best_outside) break;  // no border cell can do better
    closed_[top.cell] = epoch_;
    ++result.expanded;
    const int x = top.cell % w, y = top.cell / w;
    const float hx = heuristic(x, y);
    if (hx < nearest_h) {
      nearest_h = hx;
      nearest = top.cell;
    }
    if (!result.goal_outside && x == goal.x() && y == goal.y()) {
      reached = top.cell;
      break;
    }
    // A border cell leads out toward the goal only on the goal's side (else the straight rest
    // would cross the grid again, through whatever is there).
    const bool exit_toward_goal = (x == 0 && goal.x() < 0) || (y == 0 && goal.y() < 0) ||
                                  (x == w - 1 && goal.x() >= w) || (y == h - 1 && goal.y() >= h);
    if (result.goal_outside && exit_toward_goal) {
      const float total = top.g + hx;
      if (total < best_outside) {
        best_outside = total;
        reached = top.cell;
      }
    }
    for (int m = 0; m < 8; ++m) {
      const int dx = kMoves[m][0], dy = kMoves[m][1];
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const auto next = static_cast<std::int32_t>(map.index(nx, ny));
      if (blocked[next] || closed_[next] == epoch_) continue;
      // No corner cutting: a diagonal move needs both orthogonal neighbours free.
      if (dx != 0 && dy != 0 &&
          (blocked[map.index(x + dx, y)] || blocked[map.index(x, y + dy)]))
        continue;
      const float step = (dx != 0 && dy != 0) ? kSqrt2 : 1.0f;
      const float g = top.g + step + gain * potential[next];
      if (visit_[next] == epoch_ && g >= g_[next]) continue;
      visit_[next] = epoch_;
      g_[next] = g;
      parent_[next] = top.cell;
      heap_.push_back({key_of(g + alpha * heuristic(nx, ny), g), g, next});
      std::push_heap(heap_.begin(), heap_.end(), heap_less);
    }
  }
  if (reached >= 0 && !goal_blocked) {
    result.status = PlanStatus::kFound;
  } else {
    result.status = goal_blocked ? PlanStatus::kGoalBlocked : PlanStatus::kUnreachable;
    reached = nearest;
  }
  for (std::int32_t c = reached; c >= 0; c = parent_[c]) result.cells.emplace_back(c % w, c / w);
  std::reverse(result.cells.begin(), result.cells.end());
  result.end = result.cells.back();
  result.cost = g_[reached];
  for (std::size_t i = 1; i < result.cells.size(); ++i) {
    const Eigen::Vector2i d = result.cells[i] - result.cells[i - 1];
    result.length += (d.x() != 0 && d.y() != 0) ? std::numbers::sqrt2 : 1.0;
  }
  result.length *= map.resolution;
  return result;
}

std::vector<Eigen::Vector2i> Planner::shortcut(const mapping::GridMap& map,
                                               const std::vector<float>& potential,
                                               const std::vector<std::uint8_t>& blocked,
                                               const std::vector<Eigen::Vector2i>& cells) const {
  if (cells.size() < 3) return cells;
  // From each waypoint, along the path as far as a straight line crosses no blocked cell and no
  // cell of higher potential than the stretch of path it replaces (the first failure ends the
  // stretch: a later cell might pass again, but the walk is smooth enough without).
  std::vector<Eigen::Vector2i> waypoints{cells.front()};
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    std::size_t best = i + 1;
    float path_max = std::max(potential[map.index(cells[i].x(), cells[i].y())],
                              potential[map.index(cells[i + 1].x(), cells[i + 1].y())]);
    for (std::size_t j = i + 2; j < cells.size(); ++j) {
      path_max = std::max(path_max, potential[map.index(cells[j].x(), cells[j].y())]);
      bool clear = true;
      for (const Eigen::Vector2i& c : cells_on_segment(cells[i], cells[j])) {
        const std::size_t k = map.index(c.x(), c.y());
        if (blocked[k] || potential[k] > path_max) {
          clear = false;
          break;
        }
      }
      if (!clear) break;
      best = j;
    }
    waypoints.push_back(cells[best]);
    i = best;
  }
  return waypoints;
}

}  // namespace stereowalk::planning
