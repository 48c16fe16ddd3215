// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/nav/nav_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "stereowalk/board/fpga.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/rectification/rectify_map.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/kinematics/floor_plane.hpp"
#include "stereowalk/kinematics/frame_sync.hpp"
#include "stereowalk/kinematics/humanoid_model.hpp"
#include "stereowalk/kinematics/odometry.hpp"
#include "stereowalk/kinematics/planar_pose.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/perception/speckle_filter.hpp"
#include "stereowalk/planning/head_motion.hpp"
#include "stereowalk/robot/robot.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/nav/stereo_head.hpp"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::nav {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double wrap(double a) {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a <= 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

// The stance centre of a robot standing on `support` at world_from_support: halfway between the
// feet when they stand side by side (robot::Robot's definition).
Eigen::Vector3d stance(const kinematics::HumanoidModel& model,
                       const Eigen::Isometry3d& world_from_support, kinematics::Foot support) {
  const double side = support == kinematics::Foot::kLeft ? -model.hip_offset_y
                                                         : model.hip_offset_y;
  const Eigen::Vector3d p = world_from_support * Eigen::Vector3d(0, side, 0);
  return {p.x(), p.y(), kinematics::yaw_of(world_from_support)};
}

// The shortest collision-free path in the true world for a body of `radius`: the world's box
// footprints on a 2 cm grid, widened by the radius, A* without potential.
double shortest_true_path(const NavWorld& w, double radius) {
  constexpr double kCell = 0.02;
  mapping::GridMap map = true_world_map(w, kCell, {}, radius);
  planning::PlannerSettings s;
  s.use_potential = false;
  s.keep_margin = false;
  s.shortcuts = true;
  planning::Planner planner(s);
  const Eigen::Vector2i a = map.cell_of(w.start), b = map.cell_of(w.goal);
  if (!map.contains(a.x(), a.y()) || !map.contains(b.x(), b.y())) return 0.0;
  map.at(a.x(), a.y()) = map.at(b.x(), b.y()) = 0.0f;
  const auto r = planner.plan(map, a, b);
  return r.status == planning::PlanStatus::kFound ? r.waypoint_length : 0.0;
}

// The world turned by `yaw` about `pivot`, then shifted: X -> R (X - pivot) + pivot + shift.
Eigen::Isometry2d turn_about(const Eigen::Vector2d& pivot, double yaw,
                             const Eigen::Vector2d& shift) {
  Eigen::Isometry2d d = Eigen::Isometry2d::Identity();
  d.linear() = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  d.translation() = pivot + shift - d.linear() * pivot;
  return d;
}

}  // namespace

std::optional<robot::StepCommand> step_toward(const Eigen::Vector3d& pose,
                                              const Eigen::Vector2d& target, double last_turn) {
  const Eigen::Vector2d d = target - pose.head<2>();
  double heading_error = wrap(std::atan2(d.y(), d.x()) - pose.z());
  if (d.norm() <= 0.02 && std::abs(heading_error) <= 0.05) return std::nullopt;
  // A target nearly behind: keep turning the way the last step turned, or the robot would turn
  // left and right by turns as the heading error wraps around pi.
  if (std::abs(heading_error) > std::numbers::pi - 0.6 && heading_error * last_turn < 0)
    heading_error = std::copysign(std::abs(heading_error), last_turn);
  const double c = std::cos(pose.z()), sn = std::sin(pose.z());
  const Eigen::Vector2d local(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
  robot::StepCommand step;
  step.turn = heading_error;
  if (std::abs(heading_error) < 0.35 && d.norm() > 0.02) {
    step.forward = std::clamp(local.x(), 0.0, d.norm());
    // Sideways only on the last few centimetres: on the way the turn alone steers, and a
    // sideways correction on top of it overshoots, step after step (a zig-zag).
    if (d.norm() < 0.1) step.sideways = local.y();
  }
  return step;
}

// The camera the host knows: the calibration's rectified geometry (with the default head's
// height and pitch as priors where the file has none), or the ideal head's.
geometry::StereoCamera host_camera(const NavSettings& s) {
  geometry::StereoCamera ideal = scene::stereo_camera(scene::CameraRig{}, 0.45, std::numbers::pi / 6);
  if (!s.calibrated_camera) return ideal;
  geometry::StereoCamera c = *s.calibrated_camera;
  if (!c.camera_height) c.camera_height = ideal.camera_height;
  if (!c.camera_pitch) c.camera_pitch = ideal.camera_pitch;
  return c;
}

Eigen::Isometry3d raw_from_rectified_camera(const geometry::StereoCamera& camera) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (camera.calibration) t.linear() = camera.calibration->rect_left.transpose();
  return t;
}

struct NavRun::State {
  NavWorld world;
  NavSettings settings;
  kinematics::HumanoidModel model;
  robot::RobotSettings robot_settings;
  std::unique_ptr<robot::Robot> robot;
  std::unique_ptr<StereoHead> head;
  geometry::StereoCamera camera;
  // The rectified left camera (the one the host's points are in) in the raw left camera's
  // frame: R1 transposed, the identity for ideal cameras.
  Eigen::Isometry3d raw_from_rectified = Eigen::Isometry3d::Identity();
  scene::SensorModel sensor;
  video::Bt656Decoder decoder;
  kinematics::FrameSync<video::VideoFrame> sync;
  std::unique_ptr<kinematics::Odometry> odometry;
  std::map<std::uint16_t, std::pair<Eigen::Isometry3d, kinematics::Foot>> support_history;
  std::map<std::uint16_t, video::VideoFrame> rendered;  // decoded, waiting for delivery
  std::map<std::uint16_t, Eigen::Isometry3d> true_camera;  // world_from_camera per frame (truth)
  perception::FloorExtractor floor;
  perception::SpeckleFilter speckles;
  perception::EdgeFilter edges;
  mapping::OccupancyGrid grid;
  mapping::ScanMatcher matcher;
  // The odometry's correction: the estimated world from odometry's world, a turn about the
  // vertical and a shift on the floor (identity while no registration has moved the pose).
  Eigen::Isometry2d correction = Eigen::Isometry2d::Identity();
  // A frame of the stance so far, for the registration across the next landing: its
  // disparity, its camera and support foot in odometry's world (the current correction is
  // applied when it is used).
  struct View {
    Plane<float> disparity;
    Eigen::Isometry3d odometry_from_camera = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d world_from_support = Eigen::Isometry3d::Identity();  // odometry's
    kinematics::Foot support = kinematics::Foot::kRight;
    std::uint16_t frame = 0;
  };
  std::deque<View> stance_views;  // the last few of the stance so far, oldest first
  double view_yaw_error_sq = 0;  // summed over the accepted registrations (truth)
  planning::Planner planner;
  Eigen::Vector3d grid_pose = Eigen::Vector3d::Zero();  // where the grid is centred (estimate)
  std::vector<Eigen::Vector2d> plan;                    // world, estimated
  std::vector<Eigen::Vector2d> committed;  // the last plan's cells (world, estimated)
  planning::Gaze gaze;
  int failed_plans = 0;      // consecutive plans that got nowhere
  // Radians turned in place since the last path to the goal, as the estimate has it (not the
  // sum of the turns commanded: a walled-in walk whose commands summed to 6.3 rad had turned
  // its heading 5.4 rad one way), and the estimated heading when that was last added up (none
  // while not searching).
  double searched_turn = 0;
  std::optional<double> search_heading;
  double last_turn = 0;      // of the last step queued
  // Steps queued, and landings the joint samples have shown (each step hands the support to
  // the other foot): the next step is chosen only from a pose that includes the last one.
  std::uint64_t steps_queued = 0, landings_seen = 0;
  kinematics::Foot support_seen = kinematics::Foot::kRight;
  bool gave_up = false;
  int looking_frames = 0;  // at ground the path crosses that was never seen
  double camera_height = 0.45;
  NavMetrics metrics;
  std::vector<TrajectoryPoint> trajectory;
  Eigen::Vector3d last_truth = Eigen::Vector3d::Zero();
  bool finished = false;
  Plane<std::uint8_t> left;
  Plane<float> disparity;
  std::vector<geometry::CameraPoint> points, unspeckled, kept;  // a frame's, as filtered
  std::vector<perception::FloorPoint> classified;

  State(NavWorld w, NavSettings s)
      : world(std::move(w)),
        settings(s),
        camera(host_camera(s)),
        raw_from_rectified(raw_from_rectified_camera(camera)),
        floor(camera, settings.floor),
        speckles(camera, settings.speckles),
        edges(camera),
        grid(settings.grid),
        matcher(settings.scan_match),
        planner(settings.planner) {}

  // The stance centre as the host estimates it: odometry's, corrected.
  Eigen::Vector3d estimated_stance() const {
    const Eigen::Vector3d p =
        stance(model, odometry->world_from_support_foot(), odometry->support_foot());
    const Eigen::Vector2d xy = correction * p.head<2>();
    return {xy.x(), xy.y(), wrap(p.z() + Eigen::Rotation2Dd(correction.linear()).angle())};
  }
  // A pose in odometry's world, corrected.
  Eigen::Isometry3d corrected(const Eigen::Isometry3d& world_from_x) const {
    Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
    c.linear().topLeftCorner<2, 2>() = correction.linear();
    c.translation().head<2>() = correction.translation();
    return c * world_from_x;
  }

  // The estimate moved by `d` (world from world, on the floor): the correction takes it, and
  // the grid, centred on the estimated stance, follows it.
  void move_estimate(const Eigen::Isometry2d& d) {
    correction = d * correction;
    const Eigen::Vector3d pose = estimated_stance();
    grid.move(pose.x() - grid_pose.x(), pose.y() - grid_pose.y(), wrap(pose.z() - grid_pose.z()));
    grid_pose = pose;
  }

  // Between steps: plan, look, and the next step.
  void decide(std::uint32_t frame);
  void queue_step(const robot::StepCommand& step) {
    last_turn = robot->queue_step(step).turn;
    ++steps_queued;
  }
};

void NavRun::State::decide(std::uint32_t frame) {
  mapping::GridMap map = grid.snapshot();
  // The robot stands on its own cells: free, whatever the camera (which cannot see under the
  // robot) last made of them.
  const Eigen::Vector2i start = map.cell_of(Eigen::Vector2d::Zero());
  const auto for_disc = [&](const Eigen::Vector2i& c, double radius, auto&& f) {
    const int r = static_cast<int>(std::ceil(radius / map.resolution));
    for (int oy = -r; oy <= r; ++oy)
      for (int ox = -r; ox <= r; ++ox)
        if (map.contains(c.x() + ox, c.y() + oy) &&
            map.resolution * std::hypot(ox, oy) <= radius)
          f(c.x() + ox, c.y() + oy);
  };
  for_disc(start, settings.body_radius, [&](int x, int y) { map.at(x, y) = 0.0f; });
  const Eigen::Vector2i goal_cell = map.cell_of(world.goal - grid_pose.head<2>());
  std::vector<float> potential = planning::potential_field(map, settings.planner);
  // Commitment to the last plan (planning::commit_to_path).
  {
    std::vector<Eigen::Vector2i> corridor;
    for (const Eigen::Vector2d& w : committed)
      corridor.push_back(map.cell_of(w - grid_pose.head<2>()));
    planning::commit_to_path(map, corridor, settings.commitment_corridor,
                             settings.plan_commitment, potential);
  }
  const planning::PlanResult r = planner.plan(map, potential, start, goal_cell);
  plan.clear();
  for (const auto& c : r.waypoints)
    plan.push_back(map.centre_of(c.x(), c.y()) + grid_pose.head<2>());
  // The corridor of this plan, for the next: its cells and the straight legs the robot walks.
  committed.clear();
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    for (const Eigen::Vector2i& c : planning::cells_on_segment(r.waypoints[i], r.waypoints[i + 1]))
      committed.push_back(map.centre_of(c.x(), c.y()) + grid_pose.head<2>());
  for (const Eigen::Vector2i& c : r.cells)
    committed.push_back(map.centre_of(c.x(), c.y()) + grid_pose.head<2>());
  // A goal the map shows blocked or walled off (far cells are noisy, and unknown until seen):
  // the best partial path, toward the cell nearest the goal, still leads on while it gets the
  // robot nearer; only a plan that gets nowhere counts as failed.
  const bool found = r.status == planning::PlanStatus::kFound ||
                     r.status == planning::PlanStatus::kFoundInsideMargin;
  const bool progress =
      found || (!r.cells.empty() && (r.cells.back() - goal_cell).cast<double>().norm() + 1.5 <
                                        (start - goal_cell).cast<double>().norm());
  failed_plans = progress ? 0 : failed_plans + 1;
  // A partial path that leads nearer may end where the last one began (around a pen with
  // the goal inside, for ever): only a whole path ends the search.
  if (found) searched_turn = 0;
  if (progress) search_heading.reset();

  // Ground the path is about to cross that was never seen: the robot looks before it steps.
  // A cell it looked at for a while and still never saw floor in (a plain, texture-less
  // surface gives the stereo engine nothing to match) is no floor to walk on. Cells nearer than
  // min_look were checked on the way (they passed through the band ahead); cells behind, out
  // of the neck's reach, wait until the robot has turned toward them.
  std::vector<Eigen::Vector2i> unseen;
  {
    std::vector<std::uint8_t> listed(map.occupancy.size(), 0);
    for (const Eigen::Vector2i& c : r.cells) {
      const double along = map.resolution * (c - start).cast<double>().norm();
      if (along > settings.look_before_step) break;
      for_disc(c, settings.body_radius, [&](int x, int y) {
        const Eigen::Vector2d rel = map.resolution * Eigen::Vector2d(x - start.x(), y - start.y());
        if (rel.norm() < settings.min_look || rel.norm() > settings.look_before_step ||
            std::abs(wrap(std::atan2(rel.y(), rel.x()) - grid_pose.z())) > settings.look_bearing ||
            !map.unknown(x, y) || listed[map.index(x, y)])
          return;
        listed[map.index(x, y)] = 1;
        unseen.emplace_back(x, y);
      });
    }
  }
  if (!unseen.empty()) {
    if (++looking_frames >= settings.look_frames) {
      for (const Eigen::Vector2i& c : unseen) {
        grid.add_evidence(c.x(), c.y(), true, frame);
        grid.add_evidence(c.x(), c.y(), true, frame);
      }
      metrics.cells_never_seen += unseen.size();
      looking_frames = 0;
    }
    // Look at the nearest of them.
    const auto nearest = *std::min_element(
        unseen.begin(), unseen.end(), [&](const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
          return (a - start).squaredNorm() < (b - start).squaredNorm();
        });
    const Eigen::Vector2d d = map.centre_of(nearest.x(), nearest.y());
    gaze.pan = wrap(std::atan2(d.y(), d.x()) - grid_pose.z());
    gaze.tilt = std::atan2(camera_height, std::max(d.norm(), 0.05));
    gaze.target = nearest;
    robot->set_head(gaze.pan, gaze.tilt);
    return;
  }
  looking_frames = 0;
  gaze = planning::choose_gaze(map, grid.last_updates(), frame, Eigen::Vector2d::Zero(),
                               grid_pose.z(), r.cells);
  robot->set_head(gaze.pan, gaze.tilt);

  if (!progress) {
    // No way: stand and look (the map may change), then turn in place to see all around.
    if (search_heading) {
      searched_turn += wrap(grid_pose.z() - *search_heading);
      search_heading = grid_pose.z();
    }
    if (searched_turn >= settings.give_up_turn) {
      gave_up = true;  // turned all around, and still no way
    } else if (failed_plans >= settings.stand_and_look_frames) {
      robot::StepCommand turn;
      turn.turn = robot_settings.limits.max_turn;
      queue_step(turn);
      if (!search_heading) search_heading = grid_pose.z();
    }
    return;
  }
  // The next step: toward the first waypoint at least 10 cm away (or the goal).
  if (plan.size() < 2) return;
  Eigen::Vector2d target = plan.back();
  for (const Eigen::Vector2d& w : plan)
    if ((w - grid_pose.head<2>()).norm() >= 0.10) {
      target = w;
      break;
    }
  if (const auto step = step_toward(grid_pose, target, last_turn)) queue_step(*step);
}

NavRun::NavRun(NavWorld world, NavSettings settings)
    : s_(std::make_unique<State>(std::move(world), settings)) {
  State& s = *s_;
  if (s.settings.max_steps < 1) throw std::invalid_argument("nav: max_steps must be >= 1");
  if (s.settings.supersample < 1) throw std::invalid_argument("nav: supersample must be >= 1");
  if (!(s.settings.plan_commitment >= 0) || !(s.settings.commitment_corridor >= 0))
    throw std::invalid_argument("nav: plan_commitment and commitment_corridor must be >= 0");
  if (s.settings.view_references < 1 || s.settings.view_registration_gap < 1)
    throw std::invalid_argument("nav: view_references and view_registration_gap must be >= 1");
  if (s.settings.stand_and_look_frames < 0 || !(s.settings.give_up_turn > 0))
    throw std::invalid_argument(
        "nav: stand_and_look_frames must be >= 0 and give_up_turn positive");
  s.camera.camera_height.reset();
  s.camera.camera_pitch.reset();
  s.sensor.supersample = s.settings.supersample;
  s.robot_settings.seed = s.settings.seed;
  s.robot_settings.calibration_error_rad = s.settings.calibration_error_rad;
  s.robot_settings.start_x = s.world.start.x();
  s.robot_settings.start_y = s.world.start.y();
  s.robot_settings.start_yaw = s.world.start_yaw;
  s.robot_settings.record_delivery_log = false;
  // The robot's first frame (after one advance) is number 0, as the board's first frame is.
  s.robot_settings.first_frame_number = 0xffff;
  s.robot = std::make_unique<robot::Robot>(s.model, s.robot_settings);
  StereoHeadSettings head;
  head.engine = s.settings.engine;
  head.seed = s.settings.seed;
  s.head = std::make_unique<StereoHead>(head);
  if (s.settings.calibrated_camera) {
    if (!s.settings.calibrated_camera->calibration)
      throw std::invalid_argument("nav: the calibrated camera has no calibration");
    const board::EngineShape shape = board::engine_shape();
    s.head->upload_rectify_map(rectification::fit_stereo_map(
                                   *s.settings.calibrated_camera->calibration, shape.width,
                                   shape.height)
                                   .map);
  }  // boots the firmware, configures over the link
  s.odometry = std::make_unique<kinematics::Odometry>(
      s.model, s.robot->world_from_support_foot(), s.robot->support_foot());
  s.grid_pose = s.estimated_stance();
  s.support_seen = s.odometry->support_foot();
  s.last_truth = stance(s.model, s.robot->world_from_support_foot(), s.robot->support_foot());
  s.metrics.shortest_length = shortest_true_path(s.world, s.settings.body_radius);
  s.metrics.reachable = shortest_true_path(s.world, s.settings.planner.robot_radius) > 0;
  s.metrics.min_clearance = std::numeric_limits<double>::infinity();
}

NavRun::~NavRun() = default;

bool NavRun::done() const { return s_->finished; }
const NavMetrics& NavRun::metrics() const { return s_->metrics; }
const std::vector<TrajectoryPoint>& NavRun::trajectory() const { return s_->trajectory; }
const NavWorld& NavRun::world() const { return s_->world; }
const std::vector<Eigen::Vector2d>& NavRun::plan() const { return s_->plan; }
Eigen::Vector3d NavRun::estimated_pose() const { return s_->grid_pose; }
const Plane<std::uint8_t>& NavRun::left_image() const { return s_->left; }
const Plane<float>& NavRun::disparity() const { return s_->disparity; }
StereoHead::Stats NavRun::head_stats() const { return s_->head->stats(); }

mapping::GridMap NavRun::map() const {
  mapping::GridMap m = s_->grid.snapshot();
  m.origin += s_->grid_pose.head<2>();
  return m;
}

bool NavRun::advance() {
  State& s = *s_;
  if (s.finished) return false;
  NavMetrics& m = s.metrics;

  // ---- The world: one frame of the robot, both cameras, the engine, the video stream ----
  s.robot->advance();
  ++m.frames;
  const std::uint16_t frame_number = s.robot->frame_number();
  auto t = Clock::now();
  scene::CameraRig rig = s.robot->camera_rig();
  if (s.settings.calibrated_camera) rig.real = scene::RealCameras{};
  const scene::RenderedPair pair =
      scene::render(s.world.world, rig, s.sensor, s.settings.seed ^ m.frames);
  m.times.render += ms_since(t);
  s.true_camera[frame_number] = s.robot->world_from_camera() * s.raw_from_rectified;
  t = Clock::now();
  // The stereo board: the sensors film the pair, the FPGA (model or RTL) matches it, and its
  // video port's bytes travel to the host, which decodes them itself.
  const HeadFrame out = s.head->process({pair.left, pair.right});
  m.times.stereo += ms_since(t);
  t = Clock::now();
  s.decoder.push(out.video);
  while (auto decoded = s.decoder.next_frame()) {
    // The board's frame counter and the robot's run in step (both count camera frames from
    // 0): a frame whose number disagrees would pair the wrong joints, so it is refused.
    if (decoded->header.frame_number != frame_number) {
      ++m.frames_misnumbered;
      continue;
    }
    s.disparity = hls::disparity_to_float(decoded->disparity);
    s.rendered.emplace(decoded->header.frame_number, std::move(*decoded));
  }
  m.times.video += ms_since(t);
  s.left = pair.left;

  // ---- The host: joint samples, images, pairs ----
  t = Clock::now();
  std::vector<kinematics::SyncedFrame<video::VideoFrame>> pairs;
  for (const kinematics::JointSample& j : s.robot->take_delivered_joints()) {
    s.odometry->update(j);
    if (s.odometry->support_foot() != s.support_seen) {
      s.support_seen = s.odometry->support_foot();
      ++s.landings_seen;
    }
    s.support_history[j.frame_number] = {s.odometry->world_from_support_foot(),
                                         s.odometry->support_foot()};
    if (auto p = s.sync.push_joints(j)) pairs.push_back(std::move(*p));
  }
  for (const std::uint16_t f : s.robot->take_delivered_image_frames()) {
    auto it = s.rendered.find(f);
    if (it == s.rendered.end()) continue;
    video::VideoFrame frame = std::move(it->second);
    s.rendered.erase(it);
    if (auto p = s.sync.push_image(f, std::move(frame))) pairs.push_back(std::move(*p));
  }
  // Frames whose image was lost: nothing will ask for them.
  while (!s.rendered.empty() &&
         kinematics::frame_difference(frame_number, s.rendered.begin()->first) > 30)
    s.rendered.erase(s.rendered.begin());
  while (!s.true_camera.empty() &&
         kinematics::frame_difference(frame_number, s.true_camera.begin()->first) > 60)
    s.true_camera.erase(s.true_camera.begin());
  while (!s.support_history.empty() &&
         kinematics::frame_difference(frame_number, s.support_history.begin()->first) > 60)
    s.support_history.erase(s.support_history.begin());

  // The grid follows the estimated stance centre (equations 1 and 2 inside).
  const Eigen::Vector3d pose = s.estimated_stance();
  s.grid.move(pose.x() - s.grid_pose.x(), pose.y() - s.grid_pose.y(),
              wrap(pose.z() - s.grid_pose.z()));
  s.grid_pose = pose;

  double truth_ms = 0;
  for (auto& p : pairs) {
    const auto history = s.support_history.find(p.frame_number);
    if (history == s.support_history.end()) continue;
    const Eigen::Isometry3d foot_from_camera =
        kinematics::foot_from_camera(s.model, p.joints.angles, p.joints.support_foot) *
        s.raw_from_rectified;
    const Eigen::Isometry3d odometry_from_camera = history->second.first * foot_from_camera;
    Eigen::Isometry3d world_from_camera = s.corrected(odometry_from_camera);
    geometry::disparity_to_points(p.image.disparity, s.camera, 0, s.points);
    s.speckles.apply(s.points, s.unspeckled);
    s.edges.apply(s.unspeckled, s.kept);
    if (s.settings.register_views) {
      Plane<float> disparity = hls::disparity_to_float(p.image.disparity);
      auto& views = s.stance_views;
      if (!views.empty() && views.back().support != p.joints.support_foot) {
        // The first frame after a landing: its slip, from this view and the last few of the
        // stance before it (their poses relative to each other are the joints', exact but for
        // the calibration errors; the head pans between them, so together they see more
        // edges). A's poses (the corrected estimate so far) are taken as right.
        const Eigen::Vector2d pivot =
            s.corrected(history->second.first).translation().head<2>();  // the landed foot
        double yaw = 0, right_yaw = 0, weight = 0;
        Eigen::Vector2d shift = Eigen::Vector2d::Zero();
        for (const State::View& a : views) {
          if (kinematics::frame_difference(p.frame_number, a.frame) >
              s.settings.view_registration_gap)
            continue;
          // Both cameras through the leg that stood before the landing: it still stands on
          // the floor in the landing frame, and the same joints' calibration errors bias both
          // views alike (through the landed leg the camera is rolled by a degree or more: the
          // odometry lays the landed foot flat, as it is, but the other leg's joints disagree).
          const Eigen::Isometry3d world_from_a = s.corrected(a.odometry_from_camera);
          const Eigen::Isometry3d world_from_b = s.corrected(
              a.world_from_support *
              kinematics::foot_from_camera(s.model, p.joints.angles, a.support) *
              s.raw_from_rectified);
          const perception::ViewRegistration r = perception::register_views(
              a.disparity, world_from_a, disparity, world_from_b, s.camera, pivot,
              s.settings.view_registration);
          if (!r.accepted) continue;
          const double w = r.points;
          yaw += w * r.yaw;
          shift += w * r.shift;
          weight += w;
          // (The truth's check, as for the obstacle points: the turn that would have made
          // B's pose relative to A's the true one.)
          const auto truth_start = Clock::now();
          const auto truth_a = s.true_camera.find(a.frame);
          const auto truth_b = s.true_camera.find(p.frame_number);
          if (truth_a != s.true_camera.end() && truth_b != s.true_camera.end()) {
            const Eigen::Matrix3d right = (world_from_a * truth_a->second.inverse() *
                                           truth_b->second * world_from_b.inverse())
                                              .linear();
            right_yaw += w * std::atan2(right(1, 0), right(0, 0));
          }
          truth_ms += ms_since(truth_start);
        }
        ++m.view_registrations;
        if (weight > 0) {
          yaw /= weight;
          shift /= weight;
          const double error = wrap(yaw - right_yaw / weight);
          s.view_yaw_error_sq += error * error;
          s.move_estimate(turn_about(pivot, yaw, shift));
          world_from_camera = s.corrected(odometry_from_camera);
          ++m.view_corrections;
          m.view_yaw_error_rms =
              std::sqrt(s.view_yaw_error_sq / static_cast<double>(m.view_corrections));
        }
        views.clear();
      }
      views.push_back(State::View{std::move(disparity), odometry_from_camera,
                                  history->second.first, p.joints.support_foot, p.frame_number});
      if (views.size() > static_cast<std::size_t>(s.settings.view_references)) views.pop_front();
    }
    const perception::FloorEstimate e = s.floor.extract(
        s.kept, perception::KinematicPrior{kinematics::floor_in_camera(foot_from_camera)});
    if (e.source == perception::FloorSource::kNone) continue;
    m.floor_from_prior += e.source != perception::FloorSource::kExtracted;
    s.floor.classify(s.kept, e.floor, s.classified);
    // (The truth's check is the simulator's, not the host's: left out of the host's time.)
    const auto truth_start = Clock::now();
    if (const auto truth = s.true_camera.find(p.frame_number); truth != s.true_camera.end()) {
      const double range2 = s.settings.grid.max_range * s.settings.grid.max_range;
      for (std::size_t i = 0; i < s.kept.size(); ++i) {
        const perception::FloorPoint& f = s.classified[i];
        if (f.point_class != perception::PointClass::kObstacle &&
            f.point_class != perception::PointClass::kHole)
          continue;
        if (f.position.head<2>().squaredNorm() > range2) continue;
        ++m.obstacle_points;
        const Eigen::Vector3d w = truth->second * s.kept[i].position.cast<double>();
        m.false_obstacle_points += clearance(s.world.world, w.head<2>()) > 0.05;
      }
    }
    truth_ms += ms_since(truth_start);
    const auto tm = Clock::now();
    // The floor frame in the grid: at the camera's foot point, along its view direction.
    // Its bearing: the kinematic camera's, levelled onto the extracted floor
    // (kinematics::levelled_bearing; level_from_floor off: the kinematic camera's alone).
    const auto floor_in_grid = [&] {
      const Eigen::Vector3d forward = world_from_camera.linear().col(2);
      const double bearing =
          s.settings.level_from_floor
              ? kinematics::levelled_bearing(world_from_camera.linear(), e.floor.normal)
              : std::atan2(forward.y(), forward.x());
      Eigen::Isometry2d grid_from_floor = Eigen::Isometry2d::Identity();
      grid_from_floor.linear() = Eigen::Rotation2Dd(bearing).toRotationMatrix();
      grid_from_floor.translation() =
          world_from_camera.translation().head<2>() - s.grid_pose.head<2>();
      return grid_from_floor;
    };
    Eigen::Isometry2d grid_from_floor = floor_in_grid();
    if (s.settings.correct_odometry) {
      // Register the frame against the map before it joins it; the correction p' = R p + t
      // about the robot moves the estimated pose (and so this frame's camera) the same way.
      const mapping::ScanMatch match =
          s.matcher.match(s.grid, s.classified, grid_from_floor, s.grid_pose.head<2>());
      if (match.accepted) {
        const double g = s.settings.correction_gain;
        s.move_estimate(turn_about(s.grid_pose.head<2>(), g * match.yaw, g * match.shift));
        world_from_camera = s.corrected(odometry_from_camera);
        grid_from_floor = floor_in_grid();
        ++m.pose_corrections;
      }
    }
    s.grid.update(s.classified, grid_from_floor, static_cast<std::uint32_t>(m.frames));
    m.times.mapping += ms_since(tm);
    ++m.frames_processed;
  }
  m.times.perception += ms_since(t) - truth_ms;
  const auto& counters = s.sync.counters();
  m.images_dropped = counters.images_dropped.total();
  m.joints_dropped = counters.joints_dropped.total();

  // ---- Planning, walking and the head ----
  t = Clock::now();
  const double to_goal_estimated = (s.world.goal - s.grid_pose.head<2>()).norm();
  // The robot aims at the goal itself and stops near it, so that the odometry's drift may
  // still leave it within the world's goal radius.
  const bool reached_estimate =
      to_goal_estimated <= std::min(s.settings.arrival_radius, s.world.goal_radius);
  // The robot stands still when its last step has landed, but its joint samples reach the host
  // a frame or two later: a step chosen before then would start from the pose before the last
  // one (which turned the robot 20 degrees past its path and back, step after step).
  const bool pose_current = s.landings_seen >= s.steps_queued;
  if (!s.robot->walking() && pose_current && !reached_estimate)
    s.decide(static_cast<std::uint32_t>(m.frames));
  m.times.planning += ms_since(t);

  // ---- The truth: collisions, clearance, the walked path ----
  const Eigen::Vector3d truth =
      stance(s.model, s.robot->world_from_support_foot(), s.robot->support_foot());
  const Eigen::Vector2d body = s.robot->world_from_body().translation().head<2>();
  const double body_clearance = clearance(s.world.world, body) - s.settings.body_radius;
  m.min_clearance = std::min(m.min_clearance, body_clearance);
  if (body_clearance < 0) ++m.collisions;
  if (s.robot->steps_completed() != m.steps) {
    m.steps = s.robot->steps_completed();
    for (const auto foot : {kinematics::Foot::kLeft, kinematics::Foot::kRight}) {
      const Eigen::Vector2d f = s.robot->world_from_foot(foot).translation().head<2>();
      if (clearance(s.world.world, f) < s.settings.foot_radius) ++m.collisions;
    }
  }
  m.walked_length += (truth.head<2>() - s.last_truth.head<2>()).norm();
  s.last_truth = truth;
  s.trajectory.push_back({m.frames, truth, s.grid_pose, s.gaze.pan, s.gaze.tilt,
                          body_clearance});

  m.distance_to_goal = (s.world.goal - truth.head<2>()).norm();
  m.estimate_error = (s.grid_pose.head<2>() - truth.head<2>()).norm();
  if (reached_estimate && !s.robot->walking() && pose_current) {
    m.status = "arrived";  // as the host believes: `reached` says whether it is so
    s.finished = true;
  } else if (m.steps >= static_cast<std::uint64_t>(s.settings.max_steps)) {
    m.status = "max_steps";
    s.finished = true;
  } else if (s.gave_up) {
    m.status = "unreachable";
    s.finished = true;
  }
  if (s.finished) m.reached = m.distance_to_goal <= s.world.goal_radius;
  return !s.finished;
}

}  // namespace stereowalk::nav
