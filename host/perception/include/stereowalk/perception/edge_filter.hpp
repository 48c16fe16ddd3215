// SPDX-License-Identifier: Apache-2.0
// Foreground fattening: block matching gives the pixels of the far side of a depth edge, up to
// half a window away, the near side's disparity, so a thin band of floor behind a box's edge
// floats at the box's depth. No single pixel shows it, but the band is bounded: this drops the
// near side's pixels within that distance of a jump to a farther disparity, and with them every
// fattened pixel (and as many true ones along the edge, which the engine cannot place either).
#pragma once

#include <span>
#include <vector>

#include "stereowalk/geometry/stereo_camera.hpp"

namespace stereowalk::perception {

struct EdgeFilterSettings {
  // Pixels: the engine's window half-size plus one, as the sub-pixel peak spreads an edge over
  // one more pixel (7 x 7 -> 4). On the rendered box scenes 4 takes floor pixels seen as
  // obstacle from 1.8% to 0.9% for 1% of the floor and 5% of the boxes' pixels.
  int radius = 4;
  double jump = 1.0;  // pixels of disparity: a drop of more than this within `radius` is an edge
};

// Keeps its disparity image between frames (one per thread).
class EdgeFilter {
 public:
  // Throws std::invalid_argument for a camera StereoCamera::check refuses, a radius < 1 or a
  // jump <= 0.
  EdgeFilter(const geometry::StereoCamera& camera, const EdgeFilterSettings& settings = {});

  // The points that are not within `radius` pixels (left, right, up or down) of a point whose
  // disparity is smaller by more than `jump`, in the order given, into `kept` (cleared first).
  // Throws std::invalid_argument for a point outside the camera's image.
  void apply(std::span<const geometry::CameraPoint> points,
             std::vector<geometry::CameraPoint>& kept);

 private:
  geometry::StereoCamera camera_;
  EdgeFilterSettings settings_;
  int stride_;                  // of disparity_: the image with a border of `radius` pixels
  std::vector<float> disparity_;  // infinity where there is no point
};

// One-off form of EdgeFilter::apply.
std::vector<geometry::CameraPoint> drop_edge_bands(std::span<const geometry::CameraPoint> points,
                                                   const geometry::StereoCamera& camera,
                                                   const EdgeFilterSettings& settings = {});

}  // namespace stereowalk::perception
