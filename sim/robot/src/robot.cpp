// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/robot/robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stereowalk/kinematics/planar_pose.hpp"
#include "stereowalk/scene/noise.hpp"

namespace stereowalk::robot {

namespace {

using kinematics::Foot;
using kinematics::Joint;
using kinematics::planar_pose;
using kinematics::yaw_of;

// Independent random streams: each draws from noise::hash(stream seed, counter, counter).
enum class Stream : std::uint64_t {
  kCalibration = 1, kJointNoise, kSlip, kJointsDrop, kJointsJitter, kImagesDrop, kImagesJitter
};

std::uint64_t stream_seed(std::uint64_t seed, Stream stream) {
  return scene::noise::mix(seed ^ (static_cast<std::uint64_t>(stream) * 0x9e3779b97f4a7c15ULL));
}

double uniform(std::uint64_t seed, Stream stream, std::uint64_t a, std::int64_t b = 0) {
  return scene::noise::to_unit(
      scene::noise::hash(stream_seed(seed, stream), static_cast<std::int64_t>(a), b));
}

double gaussian(std::uint64_t seed, Stream stream, std::uint64_t a, std::int64_t b = 0) {
  return scene::noise::gaussian(stream_seed(seed, stream), static_cast<std::int64_t>(a), b);
}

double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// sin(pi k / n), exactly 0 at both ends of the step.
double half_sine(int k, int n) {
  if (k <= 0 || k >= n) return 0.0;
  return std::sin(std::numbers::pi * static_cast<double>(k) / static_cast<double>(n));
}

// A floor pose a fraction `s` of the way from `from` to `to` (x, y and yaw linearly).
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                              double s) {
  const Eigen::Vector3d p = from.translation() + s * (to.translation() - from.translation());
  const double yaw = yaw_of(from) + s * wrap_angle(yaw_of(to) - yaw_of(from));
  return planar_pose(p.x(), p.y(), yaw);
}

// Halfway between two floor poses.
Eigen::Isometry3d midpoint(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return interpolate(a, b, 0.5);
}

void require(bool ok, const char* setting, const char* problem) {
  if (!ok) throw std::invalid_argument(std::string("RobotSettings.") + setting + ": " + problem);
}

bool non_negative(double v) { return std::isfinite(v) && v >= 0; }

void require_delivery(const DeliverySettings& d, const char* latency, const char* jitter,
                      const char* drop) {
  require(d.latency_frames >= 0, latency, "must be >= 0");
  require(d.jitter_frames >= 0, jitter, "must be >= 0");
  require(d.drop_probability >= 0 && d.drop_probability <= 1, drop, "must be in [0, 1]");
}

}  // namespace

void RobotSettings::validate() const {
  require(frames_per_step >= 1, "frames_per_step", "must be >= 1");
  require(non_negative(limits.max_forward), "limits.max_forward", "must be finite and >= 0");
  require(non_negative(limits.max_sideways), "limits.max_sideways", "must be finite and >= 0");
  require(non_negative(limits.max_turn), "limits.max_turn", "must be finite and >= 0");
  require(non_negative(foot_lift), "foot_lift", "must be finite and >= 0");
  require(non_negative(body_sway), "body_sway", "must be finite and >= 0");
  require(non_negative(torso_roll_sway), "torso_roll_sway", "must be finite and >= 0");
  require(non_negative(torso_pitch_sway), "torso_pitch_sway", "must be finite and >= 0");
  require(non_negative(slip_sigma_m), "slip_sigma_m", "must be finite and >= 0");
  require(non_negative(slip_sigma_rad), "slip_sigma_rad", "must be finite and >= 0");
  require(std::isfinite(head_max_speed) && head_max_speed > 0, "head_max_speed",
          "must be finite and > 0");
  require(non_negative(calibration_error_rad), "calibration_error_rad", "must be finite and >= 0");
  require(non_negative(joint_noise_rad), "joint_noise_rad", "must be finite and >= 0");
  require_delivery(joints, "joints.latency_frames", "joints.jitter_frames",
                   "joints.drop_probability");
  require_delivery(images, "images.latency_frames", "images.jitter_frames",
                   "images.drop_probability");
  require(std::isfinite(start_x) && std::isfinite(start_y) && std::isfinite(start_yaw),
          "start_x", "start_x, start_y and start_yaw must be finite");
  require(std::isfinite(start_neck_pan) && std::isfinite(start_neck_tilt), "start_neck_pan",
          "start_neck_pan and start_neck_tilt must be finite");
}

Robot::Robot(const kinematics::HumanoidModel& model, const RobotSettings& settings)
    : model_(model), settings_(settings), support_foot_(settings.first_support) {
  model_.validate();
  settings_.validate();
  const Eigen::Isometry3d centre =
      planar_pose(settings_.start_x, settings_.start_y, settings_.start_yaw);
  const double w = model_.hip_offset_y;
  const Eigen::Isometry3d support = centre * planar_pose(0, side_sign(support_foot_) * w, 0);
  const Eigen::Isometry3d swing = centre * planar_pose(0, -side_sign(support_foot_) * w, 0);
  world_from_support_ = support;
  support_from_swing_ = support.inverse() * swing;
  support_from_body_ = midpoint(Eigen::Isometry3d::Identity(), support_from_swing_) *
                       Eigen::Translation3d(0, 0, kinematics::nominal_body_height(model_));

  for (std::size_t j = 0; j < kinematics::kJointCount; ++j) {
    const bool positive = uniform(settings_.seed, Stream::kCalibration, j) < 0.5;
    calibration_offsets_[j] = (positive ? 1.0 : -1.0) * settings_.calibration_error_rad;
  }
  pan_ = pan_target_ = std::clamp(settings_.start_neck_pan, -model_.neck_pan_limit,
                                  model_.neck_pan_limit);
  tilt_ = tilt_target_ =
      std::clamp(settings_.start_neck_tilt, model_.neck_tilt_min, model_.neck_tilt_max);
  solve_legs();
  make_sensor_outputs();
}

double Robot::side_sign(Foot foot) const { return foot == Foot::kLeft ? 1.0 : -1.0; }

std::uint16_t Robot::frame_number() const {
  return static_cast<std::uint16_t>(settings_.first_frame_number + frame_index_);
}

double Robot::step_phase() const {
  if (!step_) return 0.0;
  return static_cast<double>(step_->frame) / static_cast<double>(settings_.frames_per_step);
}

StepCommand Robot::queue_step(const StepCommand& command) {
  if (!std::isfinite(command.forward))
    throw std::invalid_argument("StepCommand.forward: not finite");
  if (!std::isfinite(command.sideways))
    throw std::invalid_argument("StepCommand.sideways: not finite");
  if (!std::isfinite(command.turn)) throw std::invalid_argument("StepCommand.turn: not finite");
  const StepLimits& l = settings_.limits;
  const StepCommand clamped{std::clamp(command.forward, -l.max_forward, l.max_forward),
                            std::clamp(command.sideways, -l.max_sideways, l.max_sideways),
                            std::clamp(command.turn, -l.max_turn, l.max_turn)};
  queue_.push_back(clamped);
  return clamped;
}

void Robot::set_head(double pan, double tilt) {
  if (!std::isfinite(pan)) throw std::invalid_argument("set_head: pan not finite");
  if (!std::isfinite(tilt)) throw std::invalid_argument("set_head: tilt not finite");
  pan_target_ = std::clamp(pan, -model_.neck_pan_limit, model_.neck_pan_limit);
  tilt_target_ = std::clamp(tilt, model_.neck_tilt_min, model_.neck_tilt_max);
}

Eigen::Isometry3d Robot::world_from_foot(Foot foot) const {
  return foot == support_foot_ ? world_from_support_ : world_from_support_ * support_from_swing_;
}

Eigen::Isometry3d Robot::world_from_camera() const {
  return world_from_body() * kinematics::body_from_camera(model_, true_angles_);
}

Eigen::Isometry3d Robot::stance_centre() const {
  return world_from_support_ * planar_pose(0, -side_sign(support_foot_) * model_.hip_offset_y, 0);
}

scene::CameraRig Robot::camera_rig() const {
  scene::CameraRig rig;
  rig.world_from_left = world_from_camera();
  return rig;
}

void Robot::advance() {
  ++frame_index_;
  if (!step_ && !queue_.empty()) {
    start_step(queue_.front());
    queue_.pop_front();
  }
  if (step_) move_step();
  move_head();
  solve_legs();
  if (step_ && step_->frame == settings_.frames_per_step) {
    // Landing: the swing foot becomes the support foot, off its planned placement by the slip;
    // the robot slides rigidly with it, so the joint angles stay as solved.
    const std::uint64_t n = steps_started_;
    const Eigen::Isometry3d slip =
        planar_pose(settings_.slip_sigma_m * gaussian(settings_.seed, Stream::kSlip, n, 0),
                    settings_.slip_sigma_m * gaussian(settings_.seed, Stream::kSlip, n, 1),
                    settings_.slip_sigma_rad * gaussian(settings_.seed, Stream::kSlip, n, 2));
    const Eigen::Isometry3d support_from_landed = step_->swing_target;
    world_from_support_ = kinematics::project_onto_floor(world_from_support_ *
                                                         support_from_landed * slip);
    support_from_swing_ = support_from_landed.inverse();
    support_from_body_ = support_from_swing_ * support_from_body_;
    support_foot_ = kinematics::other_foot(support_foot_);
    step_.reset();
    ++steps_completed_;
  }
  make_sensor_outputs();
}

void Robot::start_step(const StepCommand& command) {
  // The swing foot lands at the moved stance centre's foot position for its side.
  const double w = model_.hip_offset_y;
  const double s = side_sign(support_foot_);
  const Eigen::Isometry3d support_from_centre = planar_pose(0, -s * w, 0);
  const Eigen::Isometry3d target =
      support_from_centre * planar_pose(command.forward, command.sideways, command.turn) *
      planar_pose(0, -s * w, 0);
  step_ = ActiveStep{support_from_swing_, target, 0};
  ++steps_started_;
}

void Robot::move_step() {
  ActiveStep& step = *step_;
  ++step.frame;
  const int n = settings_.frames_per_step;
  const double t = static_cast<double>(step.frame) / static_cast<double>(n);
  const double progress = step.frame >= n ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * t));
  const double lift = half_sine(step.frame, n);
  const double s = side_sign(support_foot_);

  support_from_swing_ = interpolate(step.swing_start, step.swing_target, progress) *
                        Eigen::Translation3d(0, 0, settings_.foot_lift * lift);

  const Eigen::Isometry3d support = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d base = interpolate(midpoint(support, step.swing_start),
                                             midpoint(support, step.swing_target), progress);
  Eigen::Isometry3d body = base;
  body.translate(Eigen::Vector3d(0, s * settings_.body_sway * lift,
                                 kinematics::nominal_body_height(model_)));
  // Leaning over the support foot: a negative roll lifts the right side (leans left).
  body.rotate(Eigen::AngleAxisd(settings_.torso_pitch_sway * lift, Eigen::Vector3d::UnitY()));
  body.rotate(Eigen::AngleAxisd(-s * settings_.torso_roll_sway * lift, Eigen::Vector3d::UnitX()));
  support_from_body_ = body;
}

void Robot::move_head() {
  const double v = settings_.head_max_speed;
  pan_ += std::clamp(pan_target_ - pan_, -v, v);
  tilt_ += std::clamp(tilt_target_ - tilt_, -v, v);
}

void Robot::solve_legs() {
  const Eigen::Isometry3d body_from_support = support_from_body_.inverse();
  const Foot swing_foot = kinematics::other_foot(support_foot_);
  for (const auto& [foot, body_from_foot] :
       {std::pair{support_foot_, body_from_support},
        std::pair{swing_foot, Eigen::Isometry3d(body_from_support * support_from_swing_)}}) {
    const auto leg = kinematics::leg_inverse_kinematics(model_, foot, body_from_foot);
    if (!leg)
      throw std::runtime_error("Robot: the " + std::string(kinematics::foot_name(foot)) +
                               " foot is out of the leg's reach at frame " +
                               std::to_string(frame_index_) +
                               " (step limits or sways too large for the model)");
    true_angles_.set_leg(foot, *leg);
  }
  true_angles_[Joint::kNeckPan] = pan_;
  true_angles_[Joint::kNeckTilt] = tilt_;
}

void Robot::make_sensor_outputs() {
  const std::uint64_t i = frame_index_;
  const std::uint64_t seed = settings_.seed;
  sample_.frame_number = frame_number();
  sample_.support_foot = support_foot_;
  for (std::size_t j = 0; j < kinematics::kJointCount; ++j)
    sample_.angles[j] = true_angles_[j] + calibration_offsets_[j] +
                        settings_.joint_noise_rad *
                            gaussian(seed, Stream::kJointNoise, i, static_cast<std::int64_t>(j));

  FrameFate fate;
  fate.frame_index = i;
  fate.frame_number = sample_.frame_number;
  // Sends one item down a FIFO channel: lost, or arriving after its latency and jitter but
  // never before the item sent before it.
  const auto send = [i, seed](auto& channel, const DeliverySettings& d, Stream drop,
                              Stream jitter, auto item, bool& dropped, std::uint64_t& arrival) {
    dropped = uniform(seed, drop, i) < d.drop_probability;
    const auto extra = static_cast<std::uint64_t>(
        scene::noise::hash(stream_seed(seed, jitter), static_cast<std::int64_t>(i), 0) %
        (static_cast<std::uint64_t>(d.jitter_frames) + 1));
    arrival = std::max(i + static_cast<std::uint64_t>(d.latency_frames) + extra,
                       channel.last_arrival);
    if (dropped) return;
    channel.last_arrival = arrival;
    channel.in_flight.emplace_back(arrival, std::move(item));
  };
  send(joints_channel_, settings_.joints, Stream::kJointsDrop, Stream::kJointsJitter, sample_,
       fate.joints_dropped, fate.joints_arrival);
  send(images_channel_, settings_.images, Stream::kImagesDrop, Stream::kImagesJitter,
       sample_.frame_number, fate.image_dropped, fate.image_arrival);
  if (settings_.record_delivery_log) log_.push_back(fate);

  const auto deliver = [i](auto& channel) {
    while (!channel.in_flight.empty() && channel.in_flight.front().first <= i) {
      channel.delivered.push_back(std::move(channel.in_flight.front().second));
      channel.in_flight.pop_front();
    }
  };
  deliver(joints_channel_);
  deliver(images_channel_);
}

std::vector<kinematics::JointSample> Robot::take_delivered_joints() {
  return std::exchange(joints_channel_.delivered, {});
}

std::vector<std::uint16_t> Robot::take_delivered_image_frames() {
  return std::exchange(images_channel_.delivered, {});
}

}  // namespace stereowalk::robot
