#include "stereowalk/perception/edge_filter.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace stereowalk::perception {

EdgeFilter::EdgeFilter(const geometry::StereoCamera& camera, const EdgeFilterSettings& settings)
    : camera_(camera), settings_(settings), stride_(camera.image_width + 2 * settings.radius) {
  if (const auto problem = camera_.check()) throw std::invalid_argument("camera: " + *problem);
  if (settings_.radius < 1) throw std::invalid_argument("edge filter: radius must be >= 1");
  if (!(settings_.jump > 0)) throw std::invalid_argument("edge filter: jump must be positive");
  disparity_.assign(static_cast<std::size_t>(stride_) *
                        static_cast<std::size_t>(camera_.image_height + 2 * settings_.radius),
                    0.0f);
}

void EdgeFilter::apply(std::span<const geometry::CameraPoint> points,
                       std::vector<geometry::CameraPoint>& kept) {
  const int w = camera_.image_width, h = camera_.image_height, r = settings_.radius;
  const auto index = [&](int u, int v) {
    return static_cast<std::size_t>(v + r) * static_cast<std::size_t>(stride_) +
           static_cast<std::size_t>(u + r);
  };
  // Disparity per pixel, from depth: d = f b / z. The border stays 0 (no point).
  // All points are checked before any is written: a refused frame leaves nothing behind.
  for (const geometry::CameraPoint& p : points)
    if (p.u >= w || p.v >= h)
      throw std::invalid_argument("edge filter: point at pixel (" + std::to_string(p.u) + ", " +
                                  std::to_string(p.v) + ") outside the camera's image");
  const auto fb = static_cast<float>(camera_.fx * camera_.baseline);
  for (const geometry::CameraPoint& p : points) disparity_[index(p.u, p.v)] = fb / p.position.z();
  kept.clear();
  kept.reserve(points.size());
  const auto jump = static_cast<float>(settings_.jump);
  const float* const d = disparity_.data();
  for (const geometry::CameraPoint& p : points) {
    const std::size_t centre = index(p.u, p.v);
    const float limit = d[centre] - jump;
    bool near_edge = false;
    for (int k = 1; k <= r; ++k) {
      const std::size_t down = static_cast<std::size_t>(k) * static_cast<std::size_t>(stride_);
      const float n[4] = {d[centre - k], d[centre + k], d[centre - down], d[centre + down]};
      for (const float x : n) near_edge |= x > 0.0f && x < limit;
    }
    if (!near_edge) kept.push_back(p);
  }
  for (const geometry::CameraPoint& p : points) disparity_[index(p.u, p.v)] = 0.0f;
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
