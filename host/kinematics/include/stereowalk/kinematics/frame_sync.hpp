// SPDX-License-Identifier: Apache-2.0
// Pairs images with the joint sample of the same frame (paper, section III.B: "synchronizes
// vision and joint angle data for obtaining pairs with equal frame numbers").
//
// Images and joint samples arrive separately, each kind in increasing frame order, and either
// may lag the other by a few frames. A pair is only ever made of an image and a sample with
// equal frame numbers, never a neighbour's. What cannot be paired is dropped and counted, by
// kind and reason:
//   duplicate      the frame number equals the newest one already received of that kind;
//   out_of_order   it is older than the newest one of that kind (stale);
//   no_partner     the partner cannot come any more (the other kind's stream has passed the
//                  frame), or did not come in time: an item of frame f waits while the newest
//                  frame of its own kind is at most max_wait_frames ahead of f, or until flush().
// Frame numbers are 16-bit and wrap (65535 is followed by 0): they are compared by their
// difference modulo 65536, read as -32768..32767, so consecutive items of a kind must be less
// than 32768 frames apart (18 minutes at 30 frames per second).
//
// The image type is a template parameter (a decoded video::VideoFrame on the host, an int in
// tests); it is moved, never copied.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

#include "stereowalk/kinematics/joint_sample.hpp"

namespace stereowalk::kinematics {

// a - b for 16-bit frame numbers: the signed distance modulo 65536, in -32768..32767.
constexpr int frame_difference(std::uint16_t a, std::uint16_t b) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(a - b));
}

struct FrameSyncSettings {
  // How long an item waits for its partner, in frames of its own kind's stream.
  int max_wait_frames = 4;
};

struct DropCounts {
  std::uint64_t no_partner = 0;
  std::uint64_t duplicate = 0;
  std::uint64_t out_of_order = 0;

  std::uint64_t total() const { return no_partner + duplicate + out_of_order; }
  bool operator==(const DropCounts&) const = default;
};

struct FrameSyncCounters {
  std::uint64_t paired = 0;
  DropCounts images_dropped;
  DropCounts joints_dropped;

  bool operator==(const FrameSyncCounters&) const = default;
};

template <typename Image>
struct SyncedFrame {
  std::uint16_t frame_number = 0;
  Image image;
  JointSample joints;  // joints.frame_number == frame_number
};

template <typename Image>
class FrameSync {
 public:
  // Throws std::invalid_argument when settings.max_wait_frames is negative or 32768 or more.
  explicit FrameSync(FrameSyncSettings settings = {}) : settings_(settings) {
    if (settings_.max_wait_frames < 0 || settings_.max_wait_frames >= 32768)
      throw std::invalid_argument("FrameSyncSettings.max_wait_frames: must be in 0..32767");
  }

  // Each returns the pair the new item completes, if any (at most one).
  std::optional<SyncedFrame<Image>> push_image(std::uint16_t frame_number, Image image) {
    return push(images_, joints_, counters_.images_dropped, counters_.joints_dropped,
                frame_number, std::move(image),
                [](std::uint16_t f, Image&& im, JointSample&& js) {
                  return SyncedFrame<Image>{f, std::move(im), std::move(js)};
                });
  }
  std::optional<SyncedFrame<Image>> push_joints(JointSample sample) {
    const std::uint16_t frame_number = sample.frame_number;
    return push(joints_, images_, counters_.joints_dropped, counters_.images_dropped,
                frame_number, std::move(sample),
                [](std::uint16_t f, JointSample&& js, Image&& im) {
                  return SyncedFrame<Image>{f, std::move(im), std::move(js)};
                });
  }

  // The end of the streams: every waiting item is dropped as no_partner. The newest frame
  // numbers are kept (later items must still come after them); reset() forgets them too.
  void flush() {
    counters_.images_dropped.no_partner += images_.waiting.size();
    counters_.joints_dropped.no_partner += joints_.waiting.size();
    images_.waiting.clear();
    joints_.waiting.clear();
  }
  // flush(), and start over: the next items may have any frame numbers. Counters are kept.
  void reset() {
    flush();
    images_.newest.reset();
    joints_.newest.reset();
  }

  std::size_t waiting_images() const { return images_.waiting.size(); }
  std::size_t waiting_joints() const { return joints_.waiting.size(); }
  const FrameSyncCounters& counters() const { return counters_; }
  const FrameSyncSettings& settings() const { return settings_; }

 private:
  template <typename T>
  struct Stream {
    std::deque<std::pair<std::uint16_t, T>> waiting;  // increasing frame numbers
    std::optional<std::uint16_t> newest;              // newest frame number received
  };

  template <typename Mine, typename Theirs, typename MakePair>
  std::optional<SyncedFrame<Image>> push(Stream<Mine>& mine, Stream<Theirs>& theirs,
                                         DropCounts& my_drops, DropCounts& their_drops,
                                         std::uint16_t frame, Mine item, MakePair make_pair) {
    if (mine.newest) {
      const int ahead = frame_difference(frame, *mine.newest);
      if (ahead == 0) {
        ++my_drops.duplicate;
        return std::nullopt;
      }
      if (ahead < 0) {
        ++my_drops.out_of_order;
        return std::nullopt;
      }
    }
    mine.newest = frame;
    // Their items older than this frame have lost their partner: this stream has passed them.
    while (!theirs.waiting.empty() && frame_difference(theirs.waiting.front().first, frame) < 0) {
      theirs.waiting.pop_front();
      ++their_drops.no_partner;
    }
    std::optional<SyncedFrame<Image>> pair;
    if (!theirs.waiting.empty() && theirs.waiting.front().first == frame) {
      pair = make_pair(frame, std::move(item), std::move(theirs.waiting.front().second));
      theirs.waiting.pop_front();
      ++counters_.paired;
    } else if (theirs.newest && frame_difference(*theirs.newest, frame) > 0) {
      ++my_drops.no_partner;  // their stream has passed this frame without it
    } else {
      mine.waiting.emplace_back(frame, std::move(item));
    }
    while (!mine.waiting.empty() &&
           frame_difference(frame, mine.waiting.front().first) > settings_.max_wait_frames) {
      mine.waiting.pop_front();
      ++my_drops.no_partner;
    }
    return pair;
  }

  FrameSyncSettings settings_;
  Stream<Image> images_;
  Stream<JointSample> joints_;
  FrameSyncCounters counters_;
};

}  // namespace stereowalk::kinematics
