// SPDX-License-Identifier: Apache-2.0
// The simulated humanoid: its true state (where it stands in the world, its joint angles, the
// frame counter at 30 frames per second), walking in discrete steps, the head, and its sensors
// as the host receives them (joint samples and the frame numbers of the images, late, jittered
// and sometimes lost). The kinematics are kinematics::HumanoidModel's, so the host's forward
// kinematics of the true angles give back the true poses exactly.
//
// Walking. The robot stands on its support foot; the other (swing) foot is placed relative to
// the stance centre, the frame halfway between the feet when they stand side by side:
//   stance_centre = support_foot * (0, -+half_width, 0)  (- when the left foot supports),
// half_width = model.hip_offset_y (feet under the hips). A step command moves the stance centre
// by (forward, sideways, turn) in its own frame, and the swing foot lands at the new centre's
// foot position for its side. During the step's frames_per_step frames (phase t = k / frames,
// s(t) = (1 - cos(pi t)) / 2 as the smooth progress):
//   - the swing foot moves from where it was to the landing pose by s(t), level, lifted by
//     foot_lift * sin(pi t);
//   - the body centre moves from the midpoint of the feet before the step to the midpoint after
//     it by s(t), at the nominal standing height, shifted towards the support foot by
//     body_sway * sin(pi t), leaning over it by torso_roll_sway * sin(pi t) and forward by
//     torso_pitch_sway * sin(pi t);
//   - the legs' joint angles follow by inverse kinematics (kinematics::leg_inverse_kinematics).
// In the step's last frame the swing foot lands and becomes the support foot; that frame's
// joint sample is the first to name it. The foot lands off the commanded placement by a random
// slip (x and y ~ N(0, slip_sigma_m), yaw ~ N(0, slip_sigma_rad) in the landed foot's frame):
// the whole robot slides with it, so the joint angles do not show the slip and odometry drifts
// from the truth, as on a real robot. Commands are clamped to the step limits (not refused).
//
// Sensors, each frame (at the end of advance()): the true camera pose and a joint sample with
// that frame's number: measured = true + calibration offset + N(0, joint_noise_rad) per joint;
// the calibration offset of each joint is +calibration_error_rad or -calibration_error_rad, its
// sign drawn once per robot from the seed. Both the sample and the image (which the caller
// renders from camera_rig()) travel to the host on their own FIFO: lost with drop_probability,
// else arriving latency_frames + U{0..jitter_frames} frames later, but never before the item
// sent before it. take_delivered_*() hand out what has arrived by the current frame.
//
// Every random value is a pure function of the seed and counters (frame, step, joint): the same
// settings and the same calls give the same run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "stereowalk/kinematics/humanoid_model.hpp"
#include "stereowalk/kinematics/joint_sample.hpp"
#include "stereowalk/scene/camera_rig.hpp"

namespace stereowalk::robot {

inline constexpr double kFramesPerSecond = 30.0;

// One step: how far the stance centre moves, in its own frame.
struct StepCommand {
  double forward = 0.0;   // metres, positive forward
  double sideways = 0.0;  // metres, positive to the left
  double turn = 0.0;      // radians, positive to the left (counter-clockwise seen from above)

  bool operator==(const StepCommand&) const = default;
};

// Per step, each component's magnitude at most this.
struct StepLimits {
  double max_forward = 0.06;   // metres
  double max_sideways = 0.03;  // metres
  double max_turn = 0.35;      // radians (20 degrees)
};

// How one kind of sensor data reaches the host.
struct DeliverySettings {
  int latency_frames = 1;
  int jitter_frames = 1;  // added latency uniform in 0..jitter_frames
  double drop_probability = 0.01;
};

struct RobotSettings {
  std::uint64_t seed = 1;
  int frames_per_step = 15;  // 0.5 s
  StepLimits limits;
  double foot_lift = 0.02;          // metres, swing foot height at mid-step
  double body_sway = 0.015;         // metres, body shift towards the support foot at mid-step
  double torso_roll_sway = 0.02;    // radians, lean towards the support foot at mid-step
  double torso_pitch_sway = 0.01;   // radians, forward lean at mid-step
  double slip_sigma_m = 0.003;      // per landing, x and y of the landed foot
  double slip_sigma_rad = 0.0087;   // per landing, its yaw (0.5 degree)
  double head_max_speed = 0.05;     // radians per frame, each neck joint (1.5 rad/s)
  double calibration_error_rad = 0.0;  // each joint's sensor offset is +- this
  double joint_noise_rad = 0.0005;     // sigma of each joint's per-sample noise
  DeliverySettings joints{1, 1, 0.01};
  DeliverySettings images{3, 1, 0.02};
  std::uint16_t first_frame_number = 0;
  // Where the robot starts: its stance centre (x, y, yaw on the floor), feet side by side
  // under the hips, in the nominal standing posture, `first_support` supporting.
  double start_x = 0.0, start_y = 0.0, start_yaw = 0.0;
  kinematics::Foot first_support = kinematics::Foot::kRight;  // the left foot steps first
  double start_neck_pan = 0.0;
  double start_neck_tilt = std::numbers::pi / 6.0;
  // Keep delivery_log() (about 40 bytes a frame).
  bool record_delivery_log = true;

  // Throws std::invalid_argument naming the first bad setting (negative, not finite, a
  // probability outside [0, 1], frames_per_step < 1, head_max_speed not positive).
  void validate() const;
};

// What became of one frame's joint sample and image (ground truth for the host's counts).
struct FrameFate {
  std::uint64_t frame_index = 0;  // frames since the start
  std::uint16_t frame_number = 0;
  bool joints_dropped = false;
  bool image_dropped = false;
  std::uint64_t joints_arrival = 0;  // frame index at which it reaches the host (if not dropped)
  std::uint64_t image_arrival = 0;
};

class Robot {
 public:
  // Frame 0 (frame number settings.first_frame_number) exists at once: its state and sensor
  // outputs. Throws std::invalid_argument for a model or settings their validate() refuses.
  explicit Robot(const kinematics::HumanoidModel& model = {}, const RobotSettings& settings = {});

  // Queues a step, clamped to the step limits; returns the command as queued. Throws
  // std::invalid_argument for a component that is not finite.
  StepCommand queue_step(const StepCommand& command);
  std::size_t queued_steps() const { return queue_.size(); }
  // A step in progress or queued.
  bool walking() const { return step_.has_value() || !queue_.empty(); }
  std::uint64_t steps_completed() const { return steps_completed_; }

  // Where the head should go, clamped to the model's neck ranges; it moves there at
  // head_max_speed. Throws std::invalid_argument for an angle that is not finite.
  void set_head(double pan, double tilt);
  double head_pan_target() const { return pan_target_; }
  double head_tilt_target() const { return tilt_target_; }

  // One frame on: the next queued step starts when none is in progress, the head moves, then
  // the new frame's sensor outputs are made and those arrived by now are delivered. Throws
  // std::runtime_error if a pose is out of the legs' reach (limits or sways too large for the
  // model).
  void advance();

  // The current frame.
  std::uint64_t frame_index() const { return frame_index_; }
  std::uint16_t frame_number() const;
  double time() const { return static_cast<double>(frame_index_) / kFramesPerSecond; }
  // 0 while standing, k / frames_per_step in the k-th frame of a step (1 in the landing frame).
  double step_phase() const;

  // The truth.
  const kinematics::JointAngles& true_angles() const { return true_angles_; }
  kinematics::Foot support_foot() const { return support_foot_; }
  const Eigen::Isometry3d& world_from_support_foot() const { return world_from_support_; }
  Eigen::Isometry3d world_from_foot(kinematics::Foot foot) const;
  Eigen::Isometry3d world_from_body() const { return world_from_support_ * support_from_body_; }
  Eigen::Isometry3d world_from_camera() const;  // the left camera's optical frame
  Eigen::Isometry3d stance_centre() const;      // see above; on the floor
  // The left camera as the renderer takes it (sim/scene's default intrinsics and baseline).
  scene::CameraRig camera_rig() const;

  // This frame's joint sample as the robot sends it (measured angles).
  const kinematics::JointSample& joint_sample() const { return sample_; }
  const kinematics::JointAngles& calibration_offsets() const { return calibration_offsets_; }

  // What has reached the host since the last call, in frame order.
  std::vector<kinematics::JointSample> take_delivered_joints();
  std::vector<std::uint16_t> take_delivered_image_frames();
  // Every frame so far (if settings.record_delivery_log), index = frame_index.
  const std::vector<FrameFate>& delivery_log() const { return log_; }

  const kinematics::HumanoidModel& model() const { return model_; }
  const RobotSettings& settings() const { return settings_; }

 private:
  struct ActiveStep {
    Eigen::Isometry3d swing_start;   // support_from_swing, on the floor
    Eigen::Isometry3d swing_target;  // support_from_swing at landing, on the floor
    int frame = 0;                   // 1..frames_per_step
  };
  template <typename T>
  struct Channel {
    std::deque<std::pair<std::uint64_t, T>> in_flight;  // (arrival frame index, item)
    std::vector<T> delivered;
    std::uint64_t last_arrival = 0;
  };

  void start_step(const StepCommand& command);
  void move_step();
  void move_head();
  void solve_legs();
  void make_sensor_outputs();
  double side_sign(kinematics::Foot foot) const;

  kinematics::HumanoidModel model_;
  RobotSettings settings_;
  std::uint64_t frame_index_ = 0;
  std::uint64_t steps_started_ = 0;
  std::uint64_t steps_completed_ = 0;

  kinematics::Foot support_foot_;
  Eigen::Isometry3d world_from_support_;     // on the floor
  Eigen::Isometry3d support_from_swing_;     // now (lifted during a step)
  Eigen::Isometry3d support_from_body_;      // now
  std::deque<StepCommand> queue_;
  std::optional<ActiveStep> step_;

  double pan_ = 0.0, tilt_ = 0.0, pan_target_ = 0.0, tilt_target_ = 0.0;
  kinematics::JointAngles true_angles_;
  kinematics::JointAngles calibration_offsets_;
  kinematics::JointSample sample_;

  Channel<kinematics::JointSample> joints_channel_;
  Channel<std::uint16_t> images_channel_;
  std::vector<FrameFate> log_;
};

}  // namespace stereowalk::robot
