// SPDX-License-Identifier: Apache-2.0
// Renders a stereo pair of a World with exact ground truth (depth, disparity, occlusion).
#pragma once

#include <cstdint>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::scene {

// The two cameras' responses: out = gain * radiance + offset + N(0, noise_sigma), rounded and
// clamped to 0..255. The right camera's gain and offset differ by default, as two real sensors
// do, which is what normalized correlation has to tolerate. Noise is independent per pixel and
// per camera and comes from the render seed.
struct SensorModel {
  double noise_sigma = 1.0;
  double left_gain = 1.0, left_offset = 0.0;
  double right_gain = 1.08, right_offset = -6.0;
  int supersample = 4;  // supersample x supersample samples per pixel, box filtered
};

// Ground truth is exact, at the left pixel centres. With real cameras (CameraRig::real) the
// images are raw (distorted, not rectified) and so is the truth: the pixel's ray is the raw
// left pixel centre's (the distortion inverted), gt_depth is the hit's depth along the left
// camera's optical axis, gt_disparity is x minus the column of the same surface point in the
// raw right image (its row differs there; no block matcher measures this on raw images: see
// scene::render_rectified_truth for what a calibrated system should measure), nonocc says the
// point is inside the raw right image and seen from the true right camera centre.
struct RenderedPair {
  Plane<std::uint8_t> left, right;
  Plane<float> gt_disparity;     // left pixel centres; fx * baseline / depth, +inf: no surface
  Plane<float> gt_depth;         // metres along the left optical axis, +inf: no surface
  Plane<std::uint8_t> nonocc;    // 255: the point is visible in the right image too, else 0
};

// Deterministic: the same inputs give the same images for any number of threads. With real
// cameras every sample's ray inverts the lens (geometry::raw_ray, to 1e-12).
// threads = 0 uses the machine's cores (at most 8). Throws std::invalid_argument for a rig or
// sensor model that cannot be rendered (size, focal length, baseline, supersample < 1).
RenderedPair render(const World& world, const CameraRig& rig, const SensorModel& sensor,
                    std::uint64_t seed, unsigned threads = 0);

}  // namespace stereowalk::scene
