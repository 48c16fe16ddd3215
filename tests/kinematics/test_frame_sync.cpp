// SPDX-License-Identifier: Apache-2.0
// Frame synchronization: hand-built sequences (duplicates, out of order, waiting, 16-bit
// wraparound) and thousands of frames from the simulated robot, late, jittered and lost, where
// every pair must be the image's own frame and the counts must equal the ground truth exactly.
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/kinematics/frame_sync.hpp"
#include "stereowalk/robot/robot.hpp"

namespace {

using namespace stereowalk::kinematics;
using stereowalk::test::test_seed;
namespace robot = stereowalk::robot;

JointSample sample(std::uint16_t frame) {
  JointSample s;
  s.frame_number = frame;
  s.angles[Joint::kNeckTilt] = frame * 1e-3;  // tells samples apart
  return s;
}

TEST(FrameSync, FrameDifferenceIsModular) {
  EXPECT_EQ(frame_difference(0, 65535), 1);
  EXPECT_EQ(frame_difference(65535, 0), -1);
  EXPECT_EQ(frame_difference(5, 65530), 11);
  EXPECT_EQ(frame_difference(100, 100), 0);
  EXPECT_EQ(frame_difference(32767, 0), 32767);
  EXPECT_EQ(frame_difference(32768, 0), -32768);
}

TEST(FrameSync, HandBuiltSequence) {
  FrameSync<int> sync(FrameSyncSettings{2});
  std::vector<int> paired;
  const auto keep = [&paired](std::optional<SyncedFrame<int>> p) {
    if (!p) return;
    EXPECT_EQ(p->joints.frame_number, p->frame_number);
    EXPECT_EQ(p->image, 1000 + p->frame_number);
    EXPECT_EQ(p->joints, sample(p->frame_number));
    paired.push_back(p->frame_number);
  };
  const auto image = [&](std::uint16_t f) { keep(sync.push_image(f, 1000 + f)); };
  const auto joints = [&](std::uint16_t f) { keep(sync.push_joints(sample(f))); };

  joints(10);
  EXPECT_EQ(sync.waiting_joints(), 1u);
  image(10);    // pairs 10
  image(10);    // duplicate image
  joints(10);   // duplicate joints
  joints(11);
  joints(13);   // 11 still waits: 13 - 11 = 2 <= max_wait
  joints(12);   // out of order
  EXPECT_EQ(sync.waiting_joints(), 2u);
  image(13);    // the images passed 11: joints 11 has no partner; pairs 13
  image(12);    // out of order
  image(14);
  image(15);
  image(16);
  image(17);    // 17 - 14 > 2: image 14 waited long enough
  EXPECT_EQ(sync.waiting_images(), 3u);
  joints(16);   // the joints passed 15: image 15 has no partner; pairs 16
  joints(18);   // passed 17: image 17 has no partner; 18 waits
  image(19);    // passed 18: joints 18 has no partner; 19 waits
  EXPECT_EQ(sync.waiting_images(), 1u);
  EXPECT_EQ(sync.waiting_joints(), 0u);
  sync.flush();  // image 19 has no partner
  EXPECT_EQ(sync.waiting_images(), 0u);

  EXPECT_EQ(paired, (std::vector<int>{10, 13, 16}));
  const FrameSyncCounters& c = sync.counters();
  EXPECT_EQ(c.paired, 3u);
  EXPECT_EQ(c.images_dropped, (DropCounts{4, 1, 1}));  // 14, 15, 17, 19; 10; 12
  EXPECT_EQ(c.joints_dropped, (DropCounts{2, 1, 1}));  // 11, 18; 10; 12
}

TEST(FrameSync, ItemBehindThePartnerStreamIsDroppedAtOnce) {
  FrameSync<int> sync;
  EXPECT_FALSE(sync.push_joints(sample(6)).has_value());
  EXPECT_FALSE(sync.push_image(5, 5).has_value());  // joints are past 5 already
  EXPECT_EQ(sync.waiting_images(), 0u);
  EXPECT_EQ(sync.counters().images_dropped.no_partner, 1u);
  EXPECT_TRUE(sync.push_image(6, 6).has_value());
}

TEST(FrameSync, WrapsAroundAt65536) {
  FrameSync<int> sync(FrameSyncSettings{5});
  std::vector<int> paired;
  const auto keep = [&paired](std::optional<SyncedFrame<int>> p) {
    if (p) {
      EXPECT_EQ(p->joints.frame_number, p->frame_number);
      EXPECT_EQ(p->image, p->frame_number);
      paired.push_back(p->frame_number);
    }
  };
  for (const std::uint16_t f : {65533, 65534, 65535, 0, 1, 2}) keep(sync.push_joints(sample(f)));
  for (const std::uint16_t f : {65534, 65535, 0, 1, 2}) keep(sync.push_image(f, f));
  keep(sync.push_image(65535, 65535));  // out of order across the wrap
  keep(sync.push_joints(sample(0)));    // out of order across the wrap
  EXPECT_EQ(paired, (std::vector<int>{65534, 65535, 0, 1, 2}));
  // 65533 never gets an image: dropped when the images pass it.
  EXPECT_EQ(sync.counters().joints_dropped, (DropCounts{1, 0, 1}));
  EXPECT_EQ(sync.counters().images_dropped, (DropCounts{0, 0, 1}));
}

TEST(FrameSync, RefusesNegativeWait) {
  EXPECT_THROW(FrameSync<int>(FrameSyncSettings{-1}), std::invalid_argument);
}

struct SimRun {
  std::uint64_t images_delivered = 0, joints_delivered = 0, both_delivered = 0;
  FrameSyncCounters counters;
};

// Walks the simulated robot for `frames` frames (steps, head shaking), hands whatever reaches
// the host to a FrameSync and checks every pair against the robot's own record of that frame.
SimRun run_simulated(std::uint64_t seed, std::uint16_t first_frame, int frames,
                     int max_wait_frames) {
  robot::RobotSettings settings;
  settings.seed = seed;
  settings.first_frame_number = first_frame;
  settings.joints = {1, 3, 0.05};
  settings.images = {4, 2, 0.08};
  settings.joint_noise_rad = 0.001;
  robot::Robot bot({}, settings);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);

  FrameSync<std::uint64_t> sync(FrameSyncSettings{max_wait_frames});  // image = frame index
  std::vector<JointSample> sent{bot.joint_sample()};  // by frame index
  std::uint64_t pairs = 0;
  const auto check = [&](const std::optional<SyncedFrame<std::uint64_t>>& p) {
    if (!p) return;
    ++pairs;
    ASSERT_LT(p->image, sent.size());
    EXPECT_EQ(p->frame_number, sent[p->image].frame_number);
    EXPECT_EQ(p->joints, sent[p->image]) << "a neighbour's joints paired with frame index "
                                         << p->image;
  };
  for (int i = 1; i <= frames; ++i) {
    if (!bot.walking() && i % 40 < 20)
      bot.queue_step({0.06 * unit(rng), 0.03 * unit(rng), 0.3 * unit(rng)});
    if (i % 25 == 0) {
      const double pan = 0.8 * unit(rng), tilt = 0.5 + 0.4 * unit(rng);
      bot.set_head(pan, tilt);
    }
    bot.advance();
    sent.push_back(bot.joint_sample());
    const auto push_joints = [&] {
      for (const JointSample& s : bot.take_delivered_joints()) check(sync.push_joints(s));
    };
    const auto push_images = [&] {
      for (const std::uint16_t f : bot.take_delivered_image_frames()) {
        // The host does not know frame indices; the test recovers it from the recent number.
        const auto index = bot.frame_index() -
                           static_cast<std::uint64_t>(frame_difference(bot.frame_number(), f));
        check(sync.push_image(f, index));
      }
    };
    if (i % 2 == 0) {
      push_joints();
      push_images();
    } else {
      push_images();
      push_joints();
    }
  }
  sync.flush();
  EXPECT_EQ(pairs, sync.counters().paired);

  SimRun run;
  run.counters = sync.counters();
  const std::uint64_t now = bot.frame_index();
  for (const robot::FrameFate& fate : bot.delivery_log()) {
    const bool image = !fate.image_dropped && fate.image_arrival <= now;
    const bool joints = !fate.joints_dropped && fate.joints_arrival <= now;
    run.images_delivered += image;
    run.joints_delivered += joints;
    run.both_delivered += image && joints;
  }
  return run;
}

class FrameSyncWithRobot : public ::testing::TestWithParam<int> {};

TEST_P(FrameSyncWithRobot, CountsEqualTheGroundTruth) {
  const auto first_frame = static_cast<std::uint16_t>(GetParam());
  const std::uint64_t seed = test_seed(521 + static_cast<std::uint64_t>(GetParam()));
  // The images lag the joints by at most 4 + 2 - 1 = 5 frames: a wait of 6 never gives up on
  // an item whose partner is still coming, so the counts follow from what arrived.
  const SimRun run = run_simulated(seed, first_frame, 6000, 6);
  const FrameSyncCounters& c = run.counters;
  EXPECT_EQ(c.paired, run.both_delivered);
  EXPECT_EQ(c.images_dropped, (DropCounts{run.images_delivered - run.both_delivered, 0, 0}));
  EXPECT_EQ(c.joints_dropped, (DropCounts{run.joints_delivered - run.both_delivered, 0, 0}));
  // Losses happened on both sides (5 % and 8 % of 6000 frames).
  EXPECT_GT(c.images_dropped.no_partner, 100u);
  EXPECT_GT(c.joints_dropped.no_partner, 100u);
  EXPECT_GT(c.paired, 5000u);
}

TEST_P(FrameSyncWithRobot, ShortWaitLosesPairsButNeverMispairs) {
  const auto first_frame = static_cast<std::uint16_t>(GetParam());
  const std::uint64_t seed = test_seed(531 + static_cast<std::uint64_t>(GetParam()));
  const SimRun run = run_simulated(seed, first_frame, 3000, 3);
  const FrameSyncCounters& c = run.counters;
  EXPECT_LT(c.paired, run.both_delivered);  // joints gave up on late images
  EXPECT_GT(c.paired, run.both_delivered / 4);
  EXPECT_EQ(c.paired + c.images_dropped.total(), run.images_delivered);
  EXPECT_EQ(c.paired + c.joints_dropped.total(), run.joints_delivered);
  EXPECT_EQ(c.images_dropped.duplicate + c.images_dropped.out_of_order, 0u);
  EXPECT_EQ(c.joints_dropped.duplicate + c.joints_dropped.out_of_order, 0u);
}

// From 0, across the 16-bit wrap (65530 + 6000 frames), and from the middle.
INSTANTIATE_TEST_SUITE_P(StartFrames, FrameSyncWithRobot, ::testing::Values(0, 65530, 40000),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return "first_frame_" + std::to_string(param_info.param);
                         });

}  // namespace
