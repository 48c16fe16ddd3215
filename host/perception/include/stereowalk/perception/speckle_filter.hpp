// SPDX-License-Identifier: Apache-2.0
// Speckles: block matching on a surface with repetitive texture (wood grain) finds, here and
// there, a wrong peak that the reliability test lets through, and such pixels come in small
// patches of a disparity far off their surroundings. A patch a few pixels wide of a too small
// disparity puts points behind the surface along the view rays; since the floor behind a box is
// hidden from the camera, no later view clears them from the map, and streaks of false obstacle
// build up there over the frames. A true surface is seen as one large region of smoothly
// changing disparity: this drops the points of every 4-connected region (neighbours within
// `max_step` pixels of disparity of each other) smaller than `min_region` pixels (as OpenCV's
// filterSpeckles does on a disparity image).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "stereowalk/geometry/stereo_camera.hpp"

namespace stereowalk::perception {

struct SpeckleFilterSettings {
  // Pixels. On robodex (seed 1, its first 15 steps) the false obstacle points fell from 26380
  // to 20550, 17353 and 16748 with 20, 50 and 100: the wrong patches are mostly under 50. A
  // post 4 cm wide and 25 cm tall 2 m away is 4 x 25 pixels.
  int min_region = 50;
  // Pixels of disparity between 4-neighbours of one region: above the floor's change from row
  // to row (about baseline / camera height: 0.11 px) and a surface's noise (0.1-0.2 px), below
  // a wrong peak's offset (several pixels).
  double max_step = 1.0;
};

// Keeps its buffers between frames (one per thread).
class SpeckleFilter {
 public:
  // Throws std::invalid_argument for a camera StereoCamera::check refuses, min_region < 1 or
  // max_step <= 0.
  SpeckleFilter(const geometry::StereoCamera& camera, const SpeckleFilterSettings& settings = {});

  // The points that belong to a region of at least `min_region` points, in the order given,
  // into `kept` (cleared first). Throws std::invalid_argument for a point outside the camera's
  // image or two points at one pixel (nothing is kept then).
  void apply(std::span<const geometry::CameraPoint> points,
             std::vector<geometry::CameraPoint>& kept);

 private:
  geometry::StereoCamera camera_;
  SpeckleFilterSettings settings_;
  std::vector<float> disparity_;      // per pixel, 0 where there is no point
  std::vector<std::int32_t> region_;  // per pixel: its region's index, -1 before it is labelled
  std::vector<std::int32_t> size_;    // points per region
  std::vector<std::int32_t> stack_;   // pixels waiting in the flood fill
};

// One-off form of SpeckleFilter::apply.
std::vector<geometry::CameraPoint> drop_speckles(std::span<const geometry::CameraPoint> points,
                                                 const geometry::StereoCamera& camera,
                                                 const SpeckleFilterSettings& settings = {});

}  // namespace stereowalk::perception
