// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace stereowalk::scene {

namespace {

// Rays closer than this to their origin are ignored, so a ray cast from a surface point does
// not hit that surface again.
constexpr double kMinDistance = 1e-9;

Eigen::Matrix3d yaw_rotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

Box make_wall(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double height,
              double thickness, Texture texture) {
  const Eigen::Vector2d along = to - from;
  const Eigen::Vector2d middle = 0.5 * (from + to);
  Box wall;
  wall.centre = Eigen::Vector3d(middle.x(), middle.y(), 0.5 * height);
  wall.size = Eigen::Vector3d(along.norm(), thickness, height);
  wall.yaw = std::atan2(along.y(), along.x());
  wall.texture = std::move(texture);
  return wall;
}

RayCaster::RayCaster(World world) : world_(std::move(world)) {
  boxes_.reserve(world_.boxes.size());
  for (const Box& b : world_.boxes)
    boxes_.push_back({yaw_rotation(b.yaw).transpose(), b.centre, 0.5 * b.size, 0.5 * b.size.norm()});
  decals_.reserve(world_.decals.size());
  for (const FloorDecal& d : world_.decals) {
    const Eigen::Matrix2d world_from_decal = Eigen::Rotation2Dd(d.yaw).toRotationMatrix();
    decals_.push_back({world_from_decal.transpose(), d.centre, 0.5 * d.size});
  }
}

std::optional<SurfaceHit> RayCaster::cast(const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& direction) const {
  std::optional<SurfaceHit> best;

  // Floor and decals: the plane z = 0 seen from above.
  if (direction.z() < 0.0 && origin.z() > 0.0) {
    const double t = -origin.z() / direction.z();
    const Eigen::Vector3d p = origin + t * direction;
    const Eigen::Vector2d xy = p.head<2>();
    SurfaceHit hit;
    hit.distance = t;
    hit.point = Eigen::Vector3d(p.x(), p.y(), 0.0);
    hit.normal = Eigen::Vector3d::UnitZ();
    bool found = false;
    // The last decal lies on top.
    for (std::size_t i = decals_.size(); i-- > 0;) {
      const Eigen::Vector2d local = decals_[i].decal_from_world * (xy - decals_[i].centre);
      if (std::abs(local.x()) <= decals_[i].half_size.x() &&
          std::abs(local.y()) <= decals_[i].half_size.y()) {
        hit.kind = SurfaceHit::Kind::Decal;
        hit.index = i;
        hit.uv = local;
        found = true;
        break;
      }
    }
    if (!found && std::abs(p.x()) <= world_.floor_half_extent &&
        std::abs(p.y()) <= world_.floor_half_extent) {
      hit.kind = SurfaceHit::Kind::Floor;
      hit.uv = xy;
      found = true;
    }
    if (found && t > kMinDistance) best = hit;
  }

  // Boxes: slab test in each box's frame.
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const BoxFrame& box = boxes_[i];
    // Bounding sphere first: most rays miss most boxes.
    const Eigen::Vector3d to_centre = box.centre - origin;
    const double along = to_centre.dot(direction);
    const double off_axis_sq = to_centre.squaredNorm() - along * along;
    if (off_axis_sq > box.radius * box.radius || along < -box.radius) continue;
    if (best && along - box.radius >= best->distance) continue;
    const Eigen::Vector3d o = box.box_from_world * (origin - box.centre);
    const Eigen::Vector3d d = box.box_from_world * direction;
    double t_near = -std::numeric_limits<double>::infinity();
    double t_far = std::numeric_limits<double>::infinity();
    int near_face = -1;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (d[k] == 0.0) {
        miss = std::abs(o[k]) > box.half_size[k];
        continue;
      }
      const double inv = 1.0 / d[k];
      double t0 = (-box.half_size[k] - o[k]) * inv;
      double t1 = (box.half_size[k] - o[k]) * inv;
      // Entering through the -k face when travelling along +k.
      int face = 2 * k;
      if (t0 > t1) {
        std::swap(t0, t1);
        face = 2 * k + 1;
      }
      if (t0 > t_near) {
        t_near = t0;
        near_face = face;
      }
      t_far = std::min(t_far, t1);
      miss = t_near > t_far;
    }
    if (miss || near_face < 0 || t_near <= kMinDistance) continue;
    if (best && t_near >= best->distance) continue;

    SurfaceHit hit;
    hit.kind = SurfaceHit::Kind::Box;
    hit.index = i;
    hit.face = near_face;
    hit.distance = t_near;
    hit.point = origin + t_near * direction;
    const int axis = near_face / 2;
    Eigen::Vector3d local_normal = Eigen::Vector3d::Zero();
    local_normal[axis] = (near_face % 2 == 0) ? -1.0 : 1.0;
    hit.normal = box.box_from_world.transpose() * local_normal;
    const Eigen::Vector3d local = o + t_near * d;
    // Vertical faces: u horizontal along the face, v up; so Stripes make vertical bars.
    const Eigen::Vector2d face_uv = axis == 0   ? Eigen::Vector2d(local.y(), local.z())
                                    : axis == 1 ? Eigen::Vector2d(local.x(), local.z())
                                                : Eigen::Vector2d(local.x(), local.y());
    // Offset per face, so that noise textures differ between the faces of one box.
    hit.uv = face_uv + Eigen::Vector2d(3.7, 1.9) * static_cast<double>(near_face);
    best = hit;
  }
  return best;
}

std::optional<SurfaceHit> cast_ray(const World& world, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction) {
  return RayCaster(world).cast(origin, direction);
}

const Texture& texture_of(const World& world, const SurfaceHit& hit) {
  switch (hit.kind) {
    case SurfaceHit::Kind::Decal: return world.decals.at(hit.index).texture;
    case SurfaceHit::Kind::Box: return world.boxes.at(hit.index).texture;
    case SurfaceHit::Kind::Floor: break;
  }
  return world.floor;
}

double radiance(const World& world, const SurfaceHit& hit) {
  // Ambient plus light from above and from the front-left: the floor and box tops get 1.0,
  // faces towards the robot about 0.9, the others less, so box shapes read in the image.
  static const Eigen::Vector3d kSideLight = Eigen::Vector3d(-1.0, 0.5, 0.0).normalized();
  const double light = 0.78 + 0.22 * hit.normal.z() + 0.12 * hit.normal.dot(kSideLight);
  return light * albedo(texture_of(world, hit), hit.uv);
}

}  // namespace stereowalk::scene
