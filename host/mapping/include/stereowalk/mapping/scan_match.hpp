// SPDX-License-Identifier: Apache-2.0
// Registration of one frame's obstacle points against the occupancy grid: the small correction of
// the robot's pose that lays what the cameras see now onto what they mapped before.
//
// Why: odometry cannot see a foot slipping (paper, section III.B integrates the joints alone),
// so its heading drifts, and a heading error grows the position error with the cube of the
// distance walked: half a degree of unseen slip per step leaves the robot 0.15 m off after 70
// steps and 0.4 m after 135. Obstacles mapped a few steps ago are a better reference than that.
// This goes beyond the paper, which walks on odometry alone.
//
// The match: the frame's obstacle points (nearer than max_range, evenly thinned to max_points)
// are moved by candidate corrections p' = R(yaw) p + shift, in the grid's robot-centred,
// world-aligned frame (the robot at the origin, so the turn is about the robot); each candidate
// scores the mean of the grid's obstacle log-odds (bilinear between cell centres, 0 for free or
// unknown cells) under the moved points, less the same under the frame's floor points (floor
// seen where the map holds an obstacle speaks against the candidate). The search is a grid, coarse to fine, of turn and shift
// together. A correction is reported
// as accepted only when the points then lie mostly on mapped obstacles (min_score) and the best
// candidate beats the uncorrected pose by min_gain (both as shares of the grid's top log-odds):
// a frame seeing new obstacles, or a bare floor, corrects nothing.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stereowalk/mapping/occupancy_grid.hpp"
#include "stereowalk/perception/floor.hpp"

namespace stereowalk::mapping {

struct ScanMatchSettings {
  double max_yaw = 0.0175;    // radians searched either side (1 degree)
  double yaw_step = 0.00175;  // 0.1 degree
  // Metres searched either side, in x and in y; 0 (the default): the turn alone. The shift is
  // the weaker half on a 4 cm grid (a box is mapped to within a cell, a turn of a face seen
  // from 1 m moves it 1.7 cm per degree): in the loop it pushed the pose 10-15 cm toward the
  // boxes ahead over 1000 frames (random world 4), while the turn alone held the position
  // within 5 cm over 2000.
  double max_shift = 0.0;
  double shift_step = 0.005;
  double max_range = 1.5;     // metres from the camera's foot point: nearer points are finer
  int max_points = 300;       // obstacle points used, evenly thinned
  int min_points = 40;        // fewer obstacle points in range: no match
  // Floor points on mapped obstacles count against a candidate, this much each against an
  // obstacle point's gain: they hold a face where it was mapped from the front. Without them the
  // points of a box face seen near slide into its mapped blob, which reaches deeper than the
  // face (the far views' depth noise, and nothing behind the face to clear it).
  double floor_weight = 1.0;
  // The best score, as a share of the grid's top log-odds, below which the frame sees mostly
  // what the map does not hold yet (nothing to register against).
  double min_score = 0.3;
  // ... and by which the best must beat the uncorrected pose. Small: a step's slip (0.5 degree)
  // moves the points a fraction of a cell, and a correction not taken within a few frames is
  // lost (the map takes the frames in at the wrong heading). 0.03 let the heading drift 5-6
  // degrees in random worlds 4 and 8.
  double min_gain = 0.005;
  // The map is matched as it was up to this many matches ago (the field is rebuilt from the
  // grid every reference_every calls that had min_points; 1: every call), so that a frame taken into the map at a
  // wrong heading is not at once the reference that the next frames are turned toward. Against
  // the map of every call the heading ran away in random world 2 (3 to 17 degrees off in 200
  // frames, the walk ended 0.39 m off the goal) and drifted in world 10 (0.28 m off); against
  // the map of up to 30 calls (1 s) before, the two ended 0.10 and 0.04 m off.
  int reference_every = 30;
};

struct ScanMatch {
  bool accepted = false;
  double yaw = 0.0;                                   // radians, about the robot
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();    // metres, world-aligned
  int points = 0;                                     // obstacle points matched
  double score = 0.0, uncorrected_score = 0.0;        // mean log-odds under the points
};

// Holds the scratch between frames (the score field, the thinned points): one per grid.
class ScanMatcher {
 public:
  // Throws std::invalid_argument naming the setting for settings that cannot work (steps not
  // positive, ranges negative, min_points < 1, max_points < min_points).
  explicit ScanMatcher(ScanMatchSettings settings = {});

  // `points` as OccupancyGrid::update takes them (classified, in the floor frame of the camera
  // that saw them), grid_from_floor the same. Obstacle and hole points take part. Throws
  // std::invalid_argument for a non-finite grid_from_floor.
  // robot_position: the robot's position in the world the grid is aligned with (the same estimate
  // that moves the grid), which places an older field under today's robot-centred points.
  ScanMatch match(const OccupancyGrid& grid, std::span<const perception::FloorPoint> points,
                  const Eigen::Isometry2d& grid_from_floor,
                  const Eigen::Vector2d& robot_position = Eigen::Vector2d::Zero());

  const ScanMatchSettings& settings() const { return settings_; }

 private:
  // The field's sum under the points moved by (yaw, shift), in cell units.
  double field_sum(const std::vector<Eigen::Vector2d>& cells, double yaw,
                   const Eigen::Vector2d& shift_cells) const;
  // Per obstacle point: the obstacle points' sum less the floor points' (weighted).
  double score(double yaw, const Eigen::Vector2d& shift_cells) const;

  ScanMatchSettings settings_;
  int n_ = 0;
  std::vector<float> field_;           // n * n, ix + iy * n: obstacle log-odds, 0 elsewhere
  std::vector<Eigen::Vector2d> cells_;  // the thinned obstacle points, in cell units from the robot
  std::vector<Eigen::Vector2d> floor_cells_;  // the thinned floor points, the same
  double floor_weight_ = 0.0;  // per thinned floor point
  Eigen::Vector2d robot_cells_ = Eigen::Vector2d::Zero();  // the robot now, in the field's cells
  Eigen::Vector2d field_robot_cells_ = Eigen::Vector2d::Zero();  // ... when the field was built
  Eigen::Vector2d field_robot_position_ = Eigen::Vector2d::Zero();  // ... and its position
  float field_top_ = 0.0f;     // the field's largest value
  int calls_since_field_ = 0;  // match calls since the field was built
};

}  // namespace stereowalk::mapping
