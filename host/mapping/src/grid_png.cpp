// SPDX-License-Identifier: Apache-2.0
// The figure-11 picture of a map, drawn by a small rasterizer (capsule lines, filled triangles)
// on pixel centres: pixel (x, y) covers [x, x+1) x [y, y+1) with y growing downwards.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stereowalk/mapping/map_files.hpp"

namespace stereowalk::mapping {

namespace {

class Canvas {
 public:
  explicit Canvas(Plane<io::Rgb>& image) : image_(image) {}

  // Every pixel whose centre lies within half_width of the segment a-b.
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width,
            io::Rgb colour) {
    const Eigen::Vector2d lo = a.cwiseMin(b).array() - half_width;
    const Eigen::Vector2d hi = a.cwiseMax(b).array() + half_width;
    const Eigen::Vector2d ab = b - a;
    const double length2 = ab.squaredNorm();
    for_pixels(lo, hi, [&](const Eigen::Vector2d& p) {
      const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
      return (a + t * ab - p).squaredNorm() <= half_width * half_width;
    }, colour);
  }

  // Every pixel whose centre lies inside the triangle (either winding) or on its edges.
  void triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                io::Rgb colour) {
    const auto edge = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                         const Eigen::Vector2d& r) {
      return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    const double area = edge(a, b, c);
    if (area == 0.0) return;
    const double sign = area > 0 ? 1.0 : -1.0;
    for_pixels(a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c),
               [&](const Eigen::Vector2d& p) {
                 return sign * edge(a, b, p) >= 0 && sign * edge(b, c, p) >= 0 &&
                        sign * edge(c, a, p) >= 0;
               },
               colour);
  }

 private:
  template <typename Inside>
  void for_pixels(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Inside& inside,
                  io::Rgb colour) {
    const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
    const int x1 = std::min(image_.width() - 1, static_cast<int>(std::ceil(hi.x())));
    const int y1 = std::min(image_.height() - 1, static_cast<int>(std::ceil(hi.y())));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (inside(Eigen::Vector2d(x + 0.5, y + 0.5))) image_.at(x, y) = colour;
  }

  Plane<io::Rgb>& image_;
};

io::Rgb cell_colour(float occupancy, const io::Rgb& unknown) {
  if (occupancy < 0.0f) return unknown;
  if (occupancy < 0.5f) return {255, 255, 255};  // more likely floor than not: free
  const auto gray = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - std::min(occupancy, 1.0f))));
  return {gray, gray, gray};
}

}  // namespace

Plane<io::Rgb> render_grid(const GridMap& map, const GridPngOptions& options) {
  if (options.pixels_per_cell < 1)
    throw std::invalid_argument("render_grid: pixels_per_cell must be at least 1");
  if (!(options.arrow_spacing_cells > 0))
    throw std::invalid_argument("render_grid: arrow_spacing_cells must be positive");
  if (!(options.robot_length_cells > 0))
    throw std::invalid_argument("render_grid: robot_length_cells must be positive");
  if (map.width < 1 || map.height < 1 ||
      map.occupancy.size() != static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height))
    throw std::invalid_argument("render_grid: map occupancy size is not width * height (both >= 1)");
  if (!(map.resolution > 0)) throw std::invalid_argument("render_grid: map resolution must be positive");
  if (options.robot && !(options.robot->position.allFinite() && std::isfinite(options.robot->yaw)))
    throw std::invalid_argument("render_grid: robot pose must be finite");
  for (const Eigen::Vector2d& p : options.path)
    if (!p.allFinite()) throw std::invalid_argument("render_grid: path points must be finite");
  // Far-off points would make the rasterizer walk (and cast) absurd distances.
  const Eigen::Vector2d extent = map.resolution * Eigen::Vector2d(map.width, map.height);
  const Eigen::Vector2d centre = map.origin + 0.5 * extent;
  const double reach = 10.0 * extent.norm();
  for (const Eigen::Vector2d& p : options.path)
    if ((p - centre).norm() > reach)
      throw std::invalid_argument("render_grid: a path point lies far outside the map");
  if (options.robot && (options.robot->position - centre).norm() > reach)
    throw std::invalid_argument("render_grid: the robot lies far outside the map");
  if (static_cast<long long>(std::max(map.width, map.height)) * options.pixels_per_cell > 1 << 15)
    throw std::invalid_argument("render_grid: the picture would exceed 32768 pixels a side");

  const int ppc = options.pixels_per_cell;
  Plane<io::Rgb> image(map.width * ppc, map.height * ppc);
  for (int y = 0; y < map.height; ++y) {
    // The highest y at the top, as map_server (y_down: as a MovingAI file).
    const int top = (options.y_down ? y : map.height - 1 - y) * ppc;
    for (int x = 0; x < map.width; ++x) {
      const io::Rgb colour = cell_colour(map.at(x, y), options.unknown_colour);
      for (int py = top; py < top + ppc; ++py)
        std::fill_n(image.row(py) + x * ppc, ppc, colour);
    }
  }

  // Metres of the map's frame to continuous pixel coordinates.
  const double pixels_per_metre = ppc / map.resolution;
  const double image_height = image.height();
  const auto to_pixel = [&](const Eigen::Vector2d& m) {
    const Eigen::Vector2d c = (m - map.origin) * pixels_per_metre;
    return Eigen::Vector2d(c.x(), options.y_down ? c.y() : image_height - c.y());
  };
  Canvas canvas(image);

  if (options.path.size() >= 2) {
    const double half_width = std::max(0.75, 0.3 * ppc);
    const double head_length = 1.5 * ppc + 3.0;  // pixels
    const double spacing = options.arrow_spacing_cells * ppc;
    const auto arrow_head = [&](const Eigen::Vector2d& tip, const Eigen::Vector2d& direction) {
      const Eigen::Vector2d side(-direction.y(), direction.x());
      const Eigen::Vector2d back = tip - head_length * direction;
      canvas.triangle(tip, back + 0.6 * head_length * side, back - 0.6 * head_length * side,
                      options.path_colour);
    };
    double to_next_arrow = spacing;
    Eigen::Vector2d last_direction = Eigen::Vector2d::UnitX();
    for (std::size_t i = 1; i < options.path.size(); ++i) {
      const Eigen::Vector2d a = to_pixel(options.path[i - 1]);
      const Eigen::Vector2d b = to_pixel(options.path[i]);
      canvas.line(a, b, half_width, options.path_colour);
      const double length = (b - a).norm();
      if (length == 0.0) continue;
      last_direction = (b - a) / length;
      double along = to_next_arrow;  // from a
      for (; along < length; along += spacing) arrow_head(a + along * last_direction, last_direction);
      to_next_arrow = along - length;
    }
    arrow_head(to_pixel(options.path.back()), last_direction);  // the goal
  }

  if (options.robot) {
    const double length = options.robot_length_cells * map.resolution;  // metres
    const Eigen::Vector2d heading(std::cos(options.robot->yaw), std::sin(options.robot->yaw));
    const Eigen::Vector2d side(-heading.y(), heading.x());
    const Eigen::Vector2d& p = options.robot->position;
    const Eigen::Vector2d back = p - 0.4 * length * heading;
    canvas.triangle(to_pixel(p + 0.6 * length * heading), to_pixel(back + 0.35 * length * side),
                    to_pixel(back - 0.35 * length * side), options.robot_colour);
  }
  return image;
}

void write_grid_png(const std::filesystem::path& path, const GridMap& map,
                    const GridPngOptions& options) {
  io::write_png(path, render_grid(map, options));
}

}  // namespace stereowalk::mapping
