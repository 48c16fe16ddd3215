// SPDX-License-Identifier: Apache-2.0
// The turn (and shift on the floor) between two views of a static scene, from their disparity:
// frame A's points, carried into frame B's camera by the poses the kinematics give, must land
// where B saw the same surfaces at the same disparity. The pose error that best explains B is
// measured, not integrated.
//
// Why: a foot slips as it lands (half a degree of yaw per step on the simulated robot); the
// joints cannot see it, so odometry's heading walks at random and the position error grows as
// the walked distance to the power 1.5. Registering the views before and after each landing
// measures that step's slip directly; the estimate still drifts (each registration has its own
// noise), but by what the registration gets wrong, not by what the feet do. A column of the
// image is 0.29 degree wide (fx = 200): depth edges seen across many rows pin the turn to a
// fraction of it. Registering frame to frame, rather than against the grid, keeps the 4 cm
// cells and the map's own drift out of it.
//
//   const ViewRegistration r = register_views(disparity_a, world_from_a, disparity_b,
//                                             world_from_b, camera, pivot, settings);
//   if (r.accepted) world_from_b = r.correction() * world_from_b;   // (on the floor, in 3D)
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/plane.hpp"

namespace stereowalk::perception {

struct ViewRegistrationSettings {
  double max_yaw = 0.035;      // radians searched either side (2 degrees: 4 sigma of a slip)
  double coarse_yaw_step = 0.002;
  // Metres searched in x and y: 2 sigma of a step's slip (3 mm). A turn and a sideways shift
  // both move the image sideways (apart only by how they differ with depth): searched wider,
  // the best pairs a wrong turn with a wrong shift (measured on rendered scenes: 0.2-0.7 degree
  // off with +-25 mm).
  double max_shift = 0.006;
  double coarse_shift_step = 0.005;
  double fine_shift_step = 0.001;
  // The foot's slip as a prior: the cost rises by shift_prior pixels at a shift of shift_sigma
  // metres (quadratically). What moves the image sideways is nearly the same for a turn and a
  // shift, so the best of the truncated residuals alone often pairs a wrong turn with a wrong
  // shift; the prior settles the trade on the small shifts feet make (measured on 9 x 12 random
  // scenes with the census engine: RMS of the turn 0.142 -> 0.110 degree).
  double shift_sigma = 0.003;
  double shift_prior = 0.005;
  double fine_yaw_step = 0.0002;
  float truncation = 1.0f;     // pixels of disparity: a residual costs at most this
  // Frame A's points used: those within edge_reach pixels along their row of a disparity at
  // least edge_jump pixels farther, at most max_points of them spread evenly.
  float edge_jump = 0.5f;
  int edge_reach = 4;
  int max_points = 2000;
  // Accepted when the mean cost at the best turn +- peak_probe is higher than the best's by at
  // least min_peak pixels (a view of bare floor, or of one face seen square on, pins nothing),
  // and at least min_points of A's points land inside B's image.
  double peak_probe = 0.005;
  double min_peak = 0.01;
  int min_points = 100;
  // Registered both ways (A's points into B and B's into A), the mean taken, and accepted only
  // when the two turns agree within max_disagreement radians.
  bool both_ways = true;
  double max_disagreement = 0.015;
};

struct ViewRegistration {
  bool accepted = false;
  double yaw = 0;                                    // radians, about pivot (vertical axis)
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();   // metres, world x and y
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();
  int points = 0;       // of A's, used
  double cost = 0;      // mean truncated residual at the best pose, plus the prior, pixels
  double peak = 0;      // mean cost rise at +- peak_probe from the best turn, pixels
  double disagreement = 0;  // radians between the turns found both ways (0: one way only)
  // The correction in the world: X -> R(yaw) (X - pivot) + pivot + shift, on the floor.
  Eigen::Isometry3d correction() const;
};

// Frame A's disparity at world_from_a and B's at world_from_b (as the kinematics estimate it),
// in pixels (+inf, NaN or <= 0: none): the correction C (a turn about the vertical through
// `pivot`, then a shift on the floor; the world's z is up) for which C * world_from_b best
// explains B, A's pose taken as right. Throws std::invalid_argument when either disparity is
// not the camera's size or a setting is not positive (the searched ranges may be 0).
ViewRegistration register_views(const Plane<float>& disparity_a,
                                const Eigen::Isometry3d& world_from_a,
                                const Plane<float>& disparity_b,
                                const Eigen::Isometry3d& world_from_b,
                                const geometry::StereoCamera& camera, const Eigen::Vector2d& pivot,
                                const ViewRegistrationSettings& settings = {});

}  // namespace stereowalk::perception
