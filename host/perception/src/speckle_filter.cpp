// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/perception/speckle_filter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace stereowalk::perception {

SpeckleFilter::SpeckleFilter(const geometry::StereoCamera& camera,
                             const SpeckleFilterSettings& settings)
    : camera_(camera), settings_(settings) {
  if (const auto problem = camera_.check()) throw std::invalid_argument("camera: " + *problem);
  if (settings_.min_region < 1)
    throw std::invalid_argument("speckle filter: min_region must be >= 1");
  if (!(settings_.max_step > 0))
    throw std::invalid_argument("speckle filter: max_step must be positive");
  const auto pixels = static_cast<std::size_t>(camera_.image_width) *
                      static_cast<std::size_t>(camera_.image_height);
  disparity_.assign(pixels, 0.0f);
  region_.assign(pixels, -1);
}

void SpeckleFilter::apply(std::span<const geometry::CameraPoint> points,
                          std::vector<geometry::CameraPoint>& kept) {
  const int w = camera_.image_width, h = camera_.image_height;
  const auto index = [w](int u, int v) {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
  };
  // All points are checked before any is written: a refused frame leaves nothing behind.
  for (const geometry::CameraPoint& p : points)
    if (p.u >= w || p.v >= h)
      throw std::invalid_argument("speckle filter: point at pixel (" + std::to_string(p.u) +
                                  ", " + std::to_string(p.v) + ") outside the camera's image");
  kept.clear();
  const auto fb = static_cast<float>(camera_.fx * camera_.baseline);
  const auto clear = [&] {
    for (const geometry::CameraPoint& q : points) {
      disparity_[index(q.u, q.v)] = 0.0f;
      region_[index(q.u, q.v)] = -1;
    }
  };
  for (const geometry::CameraPoint& p : points) {
    float& d = disparity_[index(p.u, p.v)];
    if (d != 0.0f) {
      clear();
      throw std::invalid_argument("speckle filter: two points at pixel (" + std::to_string(p.u) +
                                  ", " + std::to_string(p.v) + ")");
    }
    d = fb / p.position.z();
  }

  // Flood fill from every unlabelled point, through 4-neighbours within max_step.
  const auto step = static_cast<float>(settings_.max_step);
  size_.clear();
  for (const geometry::CameraPoint& p : points) {
    const std::size_t seed = index(p.u, p.v);
    if (region_[seed] >= 0) continue;
    const auto label = static_cast<std::int32_t>(size_.size());
    std::int32_t count = 0;
    region_[seed] = label;
    stack_.assign(1, static_cast<std::int32_t>(seed));
    while (!stack_.empty()) {
      const auto i = static_cast<std::size_t>(stack_.back());
      stack_.pop_back();
      ++count;
      const int u = static_cast<int>(i % static_cast<std::size_t>(w));
      const int v = static_cast<int>(i / static_cast<std::size_t>(w));
      const float d = disparity_[i];
      const auto visit = [&](std::size_t j) {
        if (region_[j] >= 0 || disparity_[j] == 0.0f || std::abs(disparity_[j] - d) > step) return;
        region_[j] = label;
        stack_.push_back(static_cast<std::int32_t>(j));
      };
      if (u > 0) visit(i - 1);
      if (u + 1 < w) visit(i + 1);
      if (v > 0) visit(i - static_cast<std::size_t>(w));
      if (v + 1 < h) visit(i + static_cast<std::size_t>(w));
    }
    size_.push_back(count);
  }
  kept.reserve(points.size());
  for (const geometry::CameraPoint& p : points)
    if (size_[static_cast<std::size_t>(region_[index(p.u, p.v)])] >= settings_.min_region)
      kept.push_back(p);
  clear();
}

std::vector<geometry::CameraPoint> drop_speckles(std::span<const geometry::CameraPoint> points,
                                                 const geometry::StereoCamera& camera,
                                                 const SpeckleFilterSettings& settings) {
  SpeckleFilter filter(camera, settings);
  std::vector<geometry::CameraPoint> kept;
  filter.apply(points, kept);
  return kept;
}

}  // namespace stereowalk::perception
