// SPDX-License-Identifier: Apache-2.0
// The simulated world: a textured floor (z = 0), boxes standing anywhere (yaw only, so their
// sides stay vertical), walls (thin boxes) and flat decals lying on the floor, and the ray
// caster that finds the first surface along a ray.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "stereowalk/scene/texture.hpp"

namespace stereowalk::scene {

struct Box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world, metres
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // extent along the box's own x, y, z
  double yaw = 0.0;                                  // rotation about world z, radians
  Texture texture = Speckle{};
};

// A rectangle lying on the floor (a sheet of paper, a rug); later decals cover earlier ones.
struct FloorDecal {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // world x, y
  Eigen::Vector2d size = Eigen::Vector2d(0.297, 0.210);
  double yaw = 0.0;
  Texture texture = WhiteSheet{};
};

struct World {
  Texture floor = Carpet{};
  double floor_half_extent = 50.0;  // the floor is the square |x|, |y| <= this; beyond: nothing
  std::vector<FloorDecal> decals;
  std::vector<Box> boxes;  // walls are boxes too, see make_wall
  double background_level = 110.0;  // gray level where a ray hits nothing
};

// A wall standing on the floor from `from` to `to` (world x, y), `thickness` centred on that line.
Box make_wall(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double height,
              double thickness, Texture texture);

// What a ray hit: kind and index identify the surface, e.g. for ground-truth labels.
struct SurfaceHit {
  enum class Kind { Floor, Decal, Box };
  Kind kind = Kind::Floor;
  std::size_t index = 0;  // into World::decals or World::boxes
  int face = 0;           // of a box: 0..5 = -x, +x, -y, +y, -z, +z in the box's frame
  double distance = std::numeric_limits<double>::infinity();  // along the unit ray direction
  Eigen::Vector3d point = Eigen::Vector3d::Zero();             // world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();           // world, unit, facing outward
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();                // surface coordinates, metres
};

// Casts rays into a world. Holds its own copy of the world with each box's frame precomputed,
// so a ray costs a plane test plus one slab test per box.
class RayCaster {
 public:
  explicit RayCaster(World world);

  // The first surface along origin + t * direction with t > 0; direction must be unit length.
  // A ray starting inside a box does not see that box.
  std::optional<SurfaceHit> cast(const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& direction) const;
  const World& world() const { return world_; }

 private:
  struct BoxFrame {
    Eigen::Matrix3d box_from_world;  // rotation only
    Eigen::Vector3d centre;
    Eigen::Vector3d half_size;
    double radius;  // of the bounding sphere, for a cheap rejection test
  };
  struct DecalFrame {
    Eigen::Matrix2d decal_from_world;
    Eigen::Vector2d centre;
    Eigen::Vector2d half_size;
  };
  World world_;
  std::vector<BoxFrame> boxes_;
  std::vector<DecalFrame> decals_;
};

// One ray, without keeping a RayCaster around (slower per ray).
std::optional<SurfaceHit> cast_ray(const World& world, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction);

// The texture of the surface a ray hit.
const Texture& texture_of(const World& world, const SurfaceHit& hit);

// Gray level of a hit surface point: albedo times a fixed, view-independent (Lambertian)
// light, so both cameras see the same value.
double radiance(const World& world, const SurfaceHit& hit);

}  // namespace stereowalk::scene
