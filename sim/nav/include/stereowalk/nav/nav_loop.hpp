// SPDX-License-Identifier: Apache-2.0
// The closed navigation loop (paper, section VIII), frame by frame: the simulated robot at its
// true pose, both cameras rendered, disparity on the engine model, the BT.656 stream to the host;
// on the host (the same code a real robot runs) video decode, frame sync with the joint
// samples, odometry, floor extraction with the kinematic prior, the occupancy grid, A* on the
// potential field, head motion; walking and head commands back to the robot.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/plane.hpp"
#include "stereowalk/mapping/grid_map.hpp"
#include "stereowalk/mapping/occupancy_grid.hpp"
#include "stereowalk/mapping/scan_match.hpp"
#include "stereowalk/nav/nav_world.hpp"
#include "stereowalk/nav/stereo_head.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/perception/speckle_filter.hpp"
#include "stereowalk/perception/view_registration.hpp"
#include "stereowalk/planning/planner.hpp"
#include "stereowalk/robot/robot.hpp"

namespace stereowalk::nav {

struct NavSettings {
  std::uint64_t seed = 1;
  Engine engine = Engine::kModel;         // the board's FPGA: the model or the Verilated RTL
  int max_steps = 250;                    // the walk ends after this many steps
  // The host's calibration of raw cameras (camera.yaml from stereowalk calibrate). Set: the
  // robot's cameras are the simulator's real ones (scene::RealCameras, distorted raw images),
  // the stereo head rectifies on the FPGA through this calibration's grid, and the host takes
  // its rectified geometry (the rectified left camera is the raw one turned by R1). Absent:
  // ideal, rectified cameras.
  std::optional<geometry::StereoCamera> calibrated_camera;
  double arrival_radius = 0.06;           // metres: the host stops this near the goal (as it
                                          // believes; the world's goal_radius judges the truth)
  double calibration_error_rad = 0.0087;  // each joint sensor off by +- this (0.5 degree)
  int supersample = 2;                    // the renderer's, per pixel side
  double body_radius = 0.08;              // metres: the body's footprint, for collisions
  double foot_radius = 0.045;             // metres: a foot's footprint
  double look_before_step = 0.45;         // metres of the path ahead that must have been seen
  double min_look = 0.2;                  // metres: nearer ground was seen on the way there
  double look_bearing = 1.2;              // radians either side of the heading the head can see
  int look_frames = 20;                   // frames of looking at unseen ground before it counts
                                          // as no floor
  // Without a path the robot searches before it gives up: it stands and looks for
  // stand_and_look_frames, then turns in place, a step at a time, so that the cameras see all
  // around it; a full turn (give_up_turn) without a path ends the walk as unreachable.
  int stand_and_look_frames = 60;         // 2 s
  double give_up_turn = 6.3;              // radians turned in place while searching
  planning::PlannerSettings planner = [] {
    planning::PlannerSettings s;
    s.d0 = 0.2;  // 0.28 kept the body 0.27-0.31 m from every box, at 1.6-2x the shortest path
    s.potential_radius = 0.4;
    // The body (0.08 m) and 0.1 m for what the map gets wrong near it: half a cell (where in
    // its cell an obstacle lies), the sway (1.5 cm), the odometry's drift against obstacles
    // mapped a while ago and box faces mapped a few cm deep (both measured: up to 5 cm).
    s.robot_radius = 0.18;
    s.unknown = planning::UnknownCells::kCost;
    return s;
  }();
  // Each cell off the last plan's corridor (commitment_corridor metres either side of it)
  // costs this much more in the next plan (in cells of path length): as new cells are seen,
  // two ways of nearly the same cost would take turns, and the robot turned back and forth
  // between them before a box.
  double plan_commitment = 0.3;
  double commitment_corridor = 0.08;
  // Each frame's points leave out speckles (small patches of wrong peaks: on robodex's
  // wood-grained box they put false obstacles behind it, where no later view clears them;
  // min_region 1 keeps them); then the edge bands of foreground fattening.
  perception::SpeckleFilterSettings speckles;
  perception::FloorSettings floor = [] {
    perception::FloorSettings f;
    // The tails of the engine's disparity error on far floor at supersample 2: with the
    // perception default of 0.1 px, 1-2% of the floor points beyond 1.25 m were classified
    // obstacles (random worlds 4 and 9: 90% of all false obstacle points lay there); with
    // 0.2 px ten times fewer, at a tenth fewer true obstacle points.
    f.disparity_sigma = 0.2;
    return f;
  }();
  // The odometry corrected by registering each frame's obstacle points against the grid
  // (mapping::ScanMatcher), a share `correction_gain` of each accepted correction taken. Over
  // random worlds 1-30 it reached 28 (the first ten on odometry alone: 8, worlds 4 and 8 missed
  // at 0.26 and 0.30 m); five of its worst (3, 10, 17, 19, 30) did better on odometry alone
  // (0.11 m mean estimate error against 0.22), so neither is the better on every world: each
  // accepted match turns the heading by its own noise (0.5-1 degree) against a map the same
  // drift built, and holds it where obstacles mapped earlier stay in view. Off by default:
  // on robodex (a stage with a rim all round) the walk with it ended unreachable after 48
  // steps (its map grew false obstacles across the stage); on odometry alone it reached the
  // goal in 37 steps (0.08 m off, 1.12x the shortest path).
  bool correct_odometry = false;
  // Each landing's slip measured by registering the last view_references frames before it
  // against the first after it (perception::register_views), those at most
  // view_registration_gap frames apart; the pose moved by each accepted registration. On by
  // default: over random worlds 1-6 it ended nearer the truth (0.079 m against 0.099 m on
  // odometry alone, none missed against one). Robodex, once its false obstacles behind the
  // wood-grained box were mended (the speckle filter above), is reached either way on seeds
  // 1-3 (0.012-0.034 m off with it, 0.027-0.041 m on odometry alone). Off: odometry alone, as
  // the paper walks.
  bool register_views = true;
  int view_registration_gap = 10;
  int view_references = 3;  // frames of the stance before a landing registered with the next
  perception::ViewRegistrationSettings view_registration;
  // The camera's tilt and roll taken from the extracted floor, its yaw from the kinematics,
  // for the bearing at which a frame is mapped (kinematics::levelled_bearing; off: the
  // kinematic camera's alone). Off by default: it takes the 0.6 degree a tilted kinematic
  // camera starts off by (random world 12) out of the map, but with the registration on it did
  // no better on the five worlds above (0.10-0.35 m, against 0.17-0.25 m), not measured further.
  bool level_from_floor = false;
  double correction_gain = 0.5;
  mapping::ScanMatchSettings scan_match;
  mapping::OccupancyGridSettings grid = [] {
    mapping::OccupancyGridSettings g;
    g.hit_probability = 0.6;  // two frames of evidence make an obstacle, not one stray frame
    return g;
  }();
};

// One frame of the walk (the truth and what the host believed).
struct TrajectoryPoint {
  std::uint64_t frame = 0;
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();     // stance centre x, y, yaw
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();  // the same from odometry
  double head_pan = 0, head_tilt = 0;
  double clearance = 0;  // of the true body position, metres
};

struct StageTimes {  // milliseconds, summed over the run
  double render = 0, stereo = 0, video = 0, perception = 0, mapping = 0, planning = 0;
};

struct NavMetrics {
  std::string status = "walking";  // arrived (the host believes it is at the goal), max_steps,
                                   // unreachable
  bool reached = false;            // the true position within goal_radius of the goal
  double distance_to_goal = 0;     // true, metres, at the end
  int collisions = 0;              // body positions (frames) and foot landings overlapping a box
  double min_clearance = 0;        // of the true body footprint over the walk, metres
  double walked_length = 0;        // true stance-centre path, metres
  double shortest_length = 0;      // shortest collision-free path in the true world, metres
                                   // (0: none)
  bool reachable = false;          // a path in the true world keeping planner.robot_radius:
                                   // one the robot is built to take
  std::uint64_t steps = 0, frames = 0;
  std::uint64_t images_dropped = 0, joints_dropped = 0;  // FrameSync's counts
  std::uint64_t frames_processed = 0;                    // paired and through perception
  std::uint64_t frames_misnumbered = 0;  // decoded with another frame number than sent: refused
  std::uint64_t floor_from_prior = 0;  // frames whose floor was the kinematic prior
  // Perception against the truth, over every processed frame's points within the grid's range:
  // points classified obstacle or hole, and those of them that lie on free floor in the true
  // world (over 5 cm from every box's footprint).
  std::uint64_t obstacle_points = 0, false_obstacle_points = 0;
  std::uint64_t cells_never_seen = 0;  // looked at and never seen: marked as no floor
  std::uint64_t pose_corrections = 0;  // frames whose registration against the grid moved the pose
  // Landings whose views before and after were registered, and those the registration moved
  // the pose for (the rest saw too little to pin the turn).
  std::uint64_t view_registrations = 0, view_corrections = 0;
  // Against the truth: the root mean square of the accepted registrations' turn less the turn
  // that would have made frame B's pose relative to A's the true one (radians).
  double view_yaw_error_rms = 0;
  double estimate_error = 0;           // metres between the estimated and true position, at the end
  StageTimes times;
};

// The next step from `pose` (x, y, yaw, as the host believes) toward `target` (metres): a turn
// toward it, and forward once facing it within 0.35 rad (the robot clamps each to its step
// limits); sideways only within 10 cm of it. A target nearly behind (within 0.6 rad of pi) is
// turned to the side `last_turn` (the previous step's turn) turned to, so that the heading
// error's wrap at pi does not make the robot turn left and right by turns. nullopt: there
// (within 2 cm, facing it within 0.05 rad).
std::optional<robot::StepCommand> step_toward(const Eigen::Vector3d& pose,
                                              const Eigen::Vector2d& target, double last_turn);

class NavRun {
 public:
  // Throws std::invalid_argument for bad settings.
  NavRun(NavWorld world, NavSettings settings);
  ~NavRun();
  NavRun(const NavRun&) = delete;
  NavRun& operator=(const NavRun&) = delete;

  // One camera frame; false once the walk has ended (metrics().status says why).
  bool advance();
  bool done() const;

  const NavMetrics& metrics() const;
  const std::vector<TrajectoryPoint>& trajectory() const;
  const NavWorld& world() const;
  // The host's map now, in the world frame as the host believes it (origin shifted by the
  // estimated position), and the current plan's waypoints (world metres, estimated).
  mapping::GridMap map() const;
  const std::vector<Eigen::Vector2d>& plan() const;
  Eigen::Vector3d estimated_pose() const;  // x, y, yaw
  // The last rendered left image and its disparity in pixels (+inf none), for pictures.
  const Plane<std::uint8_t>& left_image() const;
  const Plane<float>& disparity() const;
  // The stereo board's counters: frames, RTL-against-model mismatches, cycles, the link.
  StereoHead::Stats head_stats() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace stereowalk::nav
