// SPDX-License-Identifier: Apache-2.0
// Map files: ROS map_server's YAML + PGM (what map_saver writes and map_server reads), and a PNG
// picture of a map in the style of the paper's figure 11 (floor white, obstacles dark, unknown
// blue, the robot as an icon, the planned path as arrows).
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/mapping/grid_map.hpp"

namespace stereowalk::mapping {

// map_saver's thresholds, written into every YAML.
inline constexpr double kMapServerOccupiedThresh = 0.65;
inline constexpr double kMapServerFreeThresh = 0.196;

// Writes `yaml_path` and the PGM beside it (same stem, ".pgm"; the YAML names it relatively),
// as map_saver does: P5, 8 bits, row 0 the top of the map (highest y); occupancy >= 0.65 -> 0,
// 0 <= occupancy <= 0.196 -> 254, otherwise (and unknown) 205. Both files are renamed into place
// only when both were written. Throws io::IoError naming the file that failed, and
// std::invalid_argument for a map whose occupancy does not match its size or whose resolution
// is not positive.
void write_map_server(const std::filesystem::path& yaml_path, const GridMap& map);

// Reads a map_server YAML (keys image, resolution, origin [x, y, yaw], occupied_thresh,
// free_thresh; optional negate (default 0) and mode (trinary, the default; scale; raw)) and its
// image (P5 or P2 PGM, 8 or 16 bits; other formats through io::read_luma), the image path taken
// relative to the YAML. Trinary: p = (255 - v) / 255 (negate: v / 255), p > occupied_thresh ->
// 1, p < free_thresh -> 0, else kUnknown; scale keeps 0 .. 1 in between as map_server's 0..99
// scale does; raw reads v / 100 (v > 100 unknown). The image's top row is the highest y. Throws
// io::IoError naming the file and the problem (missing key, bad number, missing image,
// truncated or malformed PGM, a non-zero origin yaw, which GridMap cannot hold).
GridMap read_map_server(const std::filesystem::path& yaml_path);

struct RobotPose2d {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // metres, the map's frame
  double yaw = 0.0;                                    // radians, from the map's x axis
};

struct GridPngOptions {
  int pixels_per_cell = 4;
  std::optional<RobotPose2d> robot;     // drawn as a triangle pointing along its heading
  std::vector<Eigen::Vector2d> path;    // metres, the map's frame; drawn as a polyline
  double arrow_spacing_cells = 5.0;     // an arrow head every this many cells along the path
  double robot_length_cells = 6.0;      // the robot icon's length (QRIO's feet: about 25 cm)
  io::Rgb unknown_colour{70, 110, 200};
  io::Rgb path_colour{0, 170, 0};
  io::Rgb robot_colour{230, 40, 30};
  // Row y = 0 at the top, as a MovingAI .map file reads (else the highest y, as map_server).
  bool y_down = false;
};

// The picture: each cell a pixels_per_cell square: white where p < 0.5 (floor), else gray
// 255 * (1 - p) (0.5 mid-gray .. 1 black), unknown in unknown_colour; top row the highest y (or y = 0 with y_down); the
// path over the cells, the robot over the path. Throws
// std::invalid_argument for pixels_per_cell < 1, arrow_spacing_cells or robot_length_cells not
// positive, a non-finite pose or path point, or an inconsistent map.
Plane<io::Rgb> render_grid(const GridMap& map, const GridPngOptions& options = {});
// render_grid written as PNG (io::write_png; io::IoError naming the file).
void write_grid_png(const std::filesystem::path& path, const GridMap& map,
                    const GridPngOptions& options = {});

}  // namespace stereowalk::mapping
