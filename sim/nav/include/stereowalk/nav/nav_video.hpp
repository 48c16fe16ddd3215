// SPDX-License-Identifier: Apache-2.0
// The video of a navigation run: per frame the left camera image, the disparity the host
// received (colour-coded, no match black) and the host's grid with the planned path and the
// robot, side by side with a caption. Motion-JPEG in AVI (OpenCV's own writer: no codec library
// needed), which every common video player opens.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/mapping/grid_map.hpp"

namespace stereowalk::nav {

struct VideoFrameContent {
  const Plane<std::uint8_t>* left = nullptr;  // the left camera image
  const Plane<float>* disparity = nullptr;    // pixels, +inf or NaN: no match
  const mapping::GridMap* map = nullptr;      // world metres (as the host believes)
  std::vector<Eigen::Vector2d> plan;          // world metres
  Eigen::Vector3d robot = Eigen::Vector3d::Zero();  // x, y, yaw as the host believes
  std::string caption;                        // one line under the panels
};

class NavVideo {
 public:
  // Opens `path` for writing frames of camera images width x height (the grid panel is height
  // square); disparities are scaled to 0 .. max_disparity. Throws io::IoError naming the file
  // when it cannot be opened, std::invalid_argument for sizes or rates that are not positive.
  NavVideo(const std::filesystem::path& path, double fps, int width = 352, int height = 288,
           double max_disparity = 64.0);
  ~NavVideo();
  NavVideo(const NavVideo&) = delete;
  NavVideo& operator=(const NavVideo&) = delete;

  // Throws std::invalid_argument for a frame without image, disparity or map, or whose image or
  // disparity is not width x height.
  void add(const VideoFrameContent& frame);
  // Finishes the file (also done by the destructor).
  void close();
  std::uint64_t frames() const { return frames_; }

 private:
  struct Writer;
  std::unique_ptr<Writer> writer_;
  std::filesystem::path path_;
  int width_, height_;
  double max_disparity_;
  std::uint64_t frames_ = 0;
};

}  // namespace stereowalk::nav
