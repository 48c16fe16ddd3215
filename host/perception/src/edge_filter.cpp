// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/perception/edge_filter.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace stereowalk::perception {

namespace {
constexpr float kNoPoint = std::numeric_limits<float>::infinity();
}  // namespace

EdgeFilter::EdgeFilter(const geometry::StereoCamera& camera, const EdgeFilterSettings& settings)
    : camera_(camera), settings_(settings), stride_(camera.image_width + 2 * settings.radius) {
  if (const auto problem = camera_.check()) throw std::invalid_argument("camera: " + *problem);
  if (settings_.radius < 1) throw std::invalid_argument("edge filter: radius must be >= 1");
  if (!(settings_.jump > 0)) throw std::invalid_argument("edge filter: jump must be positive");
  disparity_.assign(static_cast<std::size_t>(stride_) *
                        static_cast<std::size_t>(camera_.image_height + 2 * settings_.radius),
                    kNoPoint);
}

void EdgeFilter::apply(std::span<const geometry::CameraPoint> points,
                       std::vector<geometry::CameraPoint>& kept) {
  const int w = camera_.image_width, h = camera_.image_height, r = settings_.radius;
  const auto index = [&](int u, int v) {
    return static_cast<std::size_t>(v + r) * static_cast<std::size_t>(stride_) +
           static_cast<std::size_t>(u + r);
  };
  // Disparity per pixel, from depth: d = f b / z. Pixels without a point (and the border) hold
  // infinity, so that "a point farther by more than the jump" is "the nearest-disparity
  // neighbour below the limit": a minimum over the cross, without a branch per neighbour.
  // All points are checked before any is written: a refused frame leaves nothing behind.
  for (const geometry::CameraPoint& p : points)
    if (p.u >= w || p.v >= h)
      throw std::invalid_argument("edge filter: point at pixel (" + std::to_string(p.u) + ", " +
                                  std::to_string(p.v) + ") outside the camera's image");
  const auto fb = static_cast<float>(camera_.fx * camera_.baseline);
  // (A point behind the camera, or not finite, is no farther neighbour; it is kept itself.)
  const auto disparity_of = [fb](const geometry::CameraPoint& p) { return fb / p.position.z(); };
  for (const geometry::CameraPoint& p : points) {
    const float x = disparity_of(p);
    disparity_[index(p.u, p.v)] = x > 0.0f ? x : kNoPoint;
  }
  kept.clear();
  kept.reserve(points.size());
  const auto jump = static_cast<float>(settings_.jump);
  const float* const d = disparity_.data();
  const auto row = static_cast<std::size_t>(stride_);
  for (const geometry::CameraPoint& p : points) {
    const std::size_t centre = index(p.u, p.v);
    float farthest = kNoPoint;  // the smallest disparity in the cross around the point
    for (int k = 1; k <= r; ++k) {
      const std::size_t down = static_cast<std::size_t>(k) * row;
      farthest = std::min({farthest, d[centre - k], d[centre + k], d[centre - down],
                           d[centre + down]});
    }
    if (!(farthest < disparity_of(p) - jump)) kept.push_back(p);
  }
  for (const geometry::CameraPoint& p : points) disparity_[index(p.u, p.v)] = kNoPoint;
}

std::vector<geometry::CameraPoint> drop_edge_bands(std::span<const geometry::CameraPoint> points,
                                                   const geometry::StereoCamera& camera,
                                                   const EdgeFilterSettings& settings) {
  EdgeFilter filter(camera, settings);
  std::vector<geometry::CameraPoint> kept;
  filter.apply(points, kept);
  return kept;
}

}  // namespace stereowalk::perception
