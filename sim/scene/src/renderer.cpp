// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "stereowalk/geometry/lens.hpp"
#include "stereowalk/scene/noise.hpp"

namespace stereowalk::scene {

namespace {

// A point seen by the left camera counts as visible from the right one when the right ray
// reaches no other surface before it, up to this relative distance (1 um at 1 m).
constexpr double kVisibilityTolerance = 1e-6;

struct Camera {
  Eigen::Matrix3d world_from_camera;
  Eigen::Vector3d centre;
  const geometry::LensIntrinsics* lens = nullptr;  // a real camera's; nullptr: the ideal pinhole
};

// The ray (z = 1, optical frame) behind pixel coordinates (u, v) of one camera.
Eigen::Vector3d camera_ray(const CameraRig& rig, const Camera& camera, double u, double v) {
  return camera.lens != nullptr ? geometry::raw_ray(*camera.lens, u, v) : pixel_ray(rig, u, v);
}

void validate(const CameraRig& rig, const SensorModel& sensor) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("scene::render: " + what);
  };
  if (rig.width <= 0 || rig.height <= 0)
    fail("image size must be positive, got " + std::to_string(rig.width) + "x" +
         std::to_string(rig.height));
  if (!(rig.fx > 0.0) || !(rig.fy > 0.0)) fail("focal lengths must be positive");
  if (rig.real && !(rig.real->left.fx > 0.0 && rig.real->left.fy > 0.0 &&
                    rig.real->right.fx > 0.0 && rig.real->right.fy > 0.0))
    fail("real cameras' focal lengths must be positive");
  if (!(rig.baseline > 0.0)) fail("baseline must be positive");
  if (sensor.supersample < 1 || sensor.supersample > 64)
    fail("supersample must be in 1..64, got " + std::to_string(sensor.supersample));
  if (!(sensor.noise_sigma >= 0.0)) fail("noise sigma must be >= 0");
}

std::uint8_t to_pixel(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

// Mean radiance over supersample x supersample points of pixel (x, y), box filtered.
double pixel_radiance(const RayCaster& caster, const CameraRig& rig, const Camera& camera,
                      int x, int y, int supersample) {
  const World& world = caster.world();
  const double step = 1.0 / supersample;
  double sum = 0.0;
  for (int j = 0; j < supersample; ++j) {
    const double v = y - 0.5 + (j + 0.5) * step;
    for (int i = 0; i < supersample; ++i) {
      const double u = x - 0.5 + (i + 0.5) * step;
      const Eigen::Vector3d direction =
          (camera.world_from_camera * camera_ray(rig, camera, u, v)).normalized();
      const auto hit = caster.cast(camera.centre, direction);
      sum += hit ? radiance(world, *hit) : world.background_level;
    }
  }
  return sum / (supersample * supersample);
}

struct RowContext {
  const RayCaster& caster;
  const CameraRig& rig;
  const SensorModel& sensor;
  Camera left, right;
  std::uint64_t left_noise_seed, right_noise_seed;
};

void render_row(const RowContext& c, int y, RenderedPair& out) {
  const CameraRig& rig = c.rig;
  const SensorModel& s = c.sensor;
  for (int x = 0; x < rig.width; ++x) {
    const double left = pixel_radiance(c.caster, rig, c.left, x, y, s.supersample);
    const double right = pixel_radiance(c.caster, rig, c.right, x, y, s.supersample);
    out.left.at(x, y) = to_pixel(s.left_gain * left + s.left_offset +
                                 s.noise_sigma * noise::gaussian(c.left_noise_seed, x, y));
    out.right.at(x, y) = to_pixel(s.right_gain * right + s.right_offset +
                                  s.noise_sigma * noise::gaussian(c.right_noise_seed, x, y));

    // Ground truth at the left pixel centre.
    const Eigen::Vector3d ray_camera = camera_ray(rig, c.left, x, y).normalized();
    const auto hit = c.caster.cast(c.left.centre, c.left.world_from_camera * ray_camera);
    if (!hit) continue;  // gt stays +inf, nonocc 0
    const double depth = hit->distance * ray_camera.z();
    out.gt_depth.at(x, y) = static_cast<float>(depth);

    const Eigen::Vector3d in_right =
        c.right.world_from_camera.transpose() * (hit->point - c.right.centre);
    const bool raw = c.right.lens != nullptr;
    if (!raw) out.gt_disparity.at(x, y) = static_cast<float>(disparity_from_depth(rig, depth));
    if (in_right.z() <= 0.0) continue;
    const Eigen::Vector2d pixel_right =
        raw ? geometry::project_raw(*c.right.lens, in_right) : project(rig, in_right);
    // Raw images: the column offset to where the point lies in the raw right image (its row
    // differs there by a few pixels).
    if (raw) out.gt_disparity.at(x, y) = static_cast<float>(x - pixel_right.x());
    // Inside the right image: x between the outermost pixel centres, where the right image can
    // be interpolated; y is the same row up to rounding (the ideal pair is rectified), a row
    // inside the image for real cameras.
    constexpr double kPixelSlack = 1e-6;
    if (pixel_right.x() < -kPixelSlack || pixel_right.x() > rig.width - 1 + kPixelSlack ||
        pixel_right.y() < -0.5 || pixel_right.y() > rig.height - 0.5)
      continue;
    const Eigen::Vector3d to_point = hit->point - c.right.centre;
    const double distance = to_point.norm();
    const auto seen_right = c.caster.cast(c.right.centre, to_point / distance);
    const bool visible =
        !seen_right || seen_right->distance >= distance * (1.0 - kVisibilityTolerance);
    out.nonocc.at(x, y) = visible ? 255 : 0;
  }
}

}  // namespace

RenderedPair render(const World& world, const CameraRig& rig, const SensorModel& sensor,
                    std::uint64_t seed, unsigned threads) {
  validate(rig, sensor);
  const RayCaster caster(world);
  const Eigen::Isometry3d right_pose = world_from_right(rig);
  const RowContext context{caster,
                           rig,
                           sensor,
                           {rig.world_from_left.linear(), rig.world_from_left.translation(),
                            rig.real ? &rig.real->left : nullptr},
                           {right_pose.linear(), right_pose.translation(),
                            rig.real ? &rig.real->right : nullptr},
                           noise::mix(seed ^ 0x1eff00d5ULL),
                           noise::mix(seed ^ 0x816e7001ULL)};

  constexpr float kInf = std::numeric_limits<float>::infinity();
  RenderedPair out{Plane<std::uint8_t>(rig.width, rig.height),
                   Plane<std::uint8_t>(rig.width, rig.height),
                   Plane<float>(rig.width, rig.height, kInf),
                   Plane<float>(rig.width, rig.height, kInf),
                   Plane<std::uint8_t>(rig.width, rig.height, 0)};

  if (threads == 0) threads = std::clamp(std::thread::hardware_concurrency(), 1U, 8U);
  threads = std::min(threads, static_cast<unsigned>(rig.height));
  // Rows interleaved across threads; every pixel depends only on its own coordinates, so the
  // result does not depend on the split. Each thread writes its own rows only.
  {
    std::vector<std::jthread> workers;
    workers.reserve(threads);
    for (unsigned t = 0; t < threads; ++t)
      workers.emplace_back([&context, &out, t, threads, height = rig.height] {
        for (int y = static_cast<int>(t); y < height; y += static_cast<int>(threads))
          render_row(context, y, out);
      });
  }
  return out;
}

}  // namespace stereowalk::scene
