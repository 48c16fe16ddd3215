// SPDX-License-Identifier: Apache-2.0
// The stereo engine's video output (docs/video-format.md is the specification): a BT.656-style
// stream of 8-bit samples carrying one frame header (an ancillary-data packet in line 0) and one
// 4-sample word per image pixel. encode_frame is the reference encoder, byte for byte what
// rtl/stereo_bt656_formatter.sv emits; Bt656Decoder is the receiver.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::video {

// ---- Format constants (docs/video-format.md) ----------------------------------------------------
inline constexpr std::uint8_t kFormatVersion = 2;
inline constexpr std::uint8_t kModeDisparity = 0;    // disparity, reliability, flags
inline constexpr std::uint8_t kModeLuma = 1;         // the left camera's luma
inline constexpr std::uint8_t kModeTestPattern = 2;  // generated from the header
inline constexpr std::uint8_t kAncDid = 0x53;
inline constexpr std::uint8_t kAncSdid = 0x01;
inline constexpr int kAncUserWords = 21;
inline constexpr std::uint8_t kPayloadMin = 0x10;  // payload sample = 0x10 + v, v in 0..127
inline constexpr std::uint8_t kPayloadMax = 0x8f;
inline constexpr int kMaxDimension = (1 << 14) - 1;  // width and height are two 7-bit groups
inline constexpr int kMaxFlagValue = 127;            // flags travel as 7 bits
inline constexpr int kMaxDisparity16 = 1023;         // disparity16 travels as 10 bits
inline constexpr int kMaxDispRegister = 63;  // DISP_OFFSET, DISP_MIN, DISP_MAX, LR_MAX_DIFF: 6 bits

// Timing reference code XY = {1, F, V, H, P3, P2, P1, P0} with F = 0.
constexpr std::uint8_t timing_code(bool v, bool h) {
  const unsigned f = 0;
  const unsigned vv = v ? 1 : 0;
  const unsigned hh = h ? 1 : 0;
  return static_cast<std::uint8_t>(0x80 | f << 6 | vv << 5 | hh << 4 | (vv ^ hh) << 3 |
                                   (f ^ hh) << 2 | (f ^ vv) << 1 | (f ^ vv ^ hh));
}
inline constexpr std::uint8_t kEavBlanking = timing_code(true, true);   // 0xB6
inline constexpr std::uint8_t kSavBlanking = timing_code(true, false);  // 0xAB
inline constexpr std::uint8_t kEavActive = timing_code(false, true);    // 0x9D
inline constexpr std::uint8_t kSavActive = timing_code(false, false);   // 0x80

// Bytes of one frame of this size: line 0 (EAV, 7 ANC words, SAV, width blanking words) and
// `height` lines (EAV, SAV, width pixel words), 4 bytes a word.
constexpr std::size_t frame_bytes(int width, int height) {
  const auto w = static_cast<std::size_t>(width);
  return 4 * ((9 + w) + static_cast<std::size_t>(height) * (2 + w));
}

// ---- Frames
// ---------------------------------------------------------------------------------------
struct FrameHeader {
  std::uint16_t frame_number = 0;
  std::uint8_t status = 0;  // engine status byte, bits 6..0
  std::uint8_t mode = kModeDisparity;
  int width = 352;
  int height = 288;
  int window = hls::kDefaultWindow;
  hls::EngineParams params = hls::EngineParams::defaults();

  bool operator==(const FrameHeader&) const = default;
};

// A problem with a header the stream cannot carry (values out of their fields, unsupported
// window, size below the window), or nullopt when it can be sent.
std::optional<std::string> check_header(const FrameHeader& header);

struct VideoFrame {
  FrameHeader header;
  hls::DisparityFrame disparity;  // modes 0 and 2 (empty planes in mode 1)
  Plane<std::uint8_t> luma;       // mode 1 (empty in modes 0 and 2)
};

// Whether the engine computes pixel (x, y) of a mode-0 frame (else it is sent as BORDER).
constexpr bool is_computed_pixel(const FrameHeader& h, int x, int y) {
  const int q = hls::window_reach(h.window);
  return x >= q && x < h.width - q && y >= q && y < h.height - q;
}

// The mode-2 frame of this header: disparity16 = (x + 2y + n) mod 1024,
// reliability = (x xor y) mod 256, flags = (y + n) mod 128.
hls::DisparityFrame test_pattern(const FrameHeader& header);

// ---- Reference encoder
// ----------------------------------------------------------------------------- The exact bytes the
// RTL formatter emits for one frame (its valid words, sample 0 first). Mode 0: computed pixels from
// `frame` (which must be header.width x header.height; the values at the positions the engine does
// not compute are ignored: those go out as BORDER pixels); mode 2: `frame` is ignored (may be
// empty). Throws std::invalid_argument (with the reason) on a header check_header refuses, mode 1,
// a size mismatch, or a pixel the format cannot carry (disparity16 > 1023, flags > 127).
std::vector<std::uint8_t> encode_frame(const FrameHeader& header, const hls::DisparityFrame& frame);
// Mode 1 (luma, sent as clamp(luma, 1, 254)); mode 2 ignores `luma`; mode 0 throws.
std::vector<std::uint8_t> encode_frame(const FrameHeader& header, const Plane<std::uint8_t>& luma);
// Either of the above, by frame.header.mode.
std::vector<std::uint8_t> encode_frame(const VideoFrame& frame);

// ---- Decoder
// ---------------------------------------------------------------------------------------
struct DecoderLimits {
  int max_width = 2048;  // larger headers are rejected as implausible (bounds the allocation)
  int max_height = 2048;
  std::size_t max_queued_frames = 4;  // completed frames not yet taken; the oldest is dropped
};

// A receiver of the stream. Push bytes in any chunking; completed frames queue up for
// next_frame(). A frame that breaks the format is rejected (counted, with the reason in
// last_rejection()) and decoding resumes at the next line 0 (EAV with V = 1). Bytes outside
// frames are skipped and counted. Memory is bounded by the limits, whatever the input.
class Bt656Decoder {
 public:
  explicit Bt656Decoder(DecoderLimits limits = {});

  void push(std::span<const std::uint8_t> bytes);
  void push(std::uint8_t byte);
  // The stream has ended (or paused for good): a frame in progress is rejected now instead of
  // when the next bytes arrive.
  void end_of_stream();

  // The oldest completed frame, or nullopt.
  std::optional<VideoFrame> next_frame();
  std::size_t frames_queued() const { return queue_.size(); }

  std::uint64_t frames_decoded() const { return frames_decoded_; }
  std::uint64_t frames_rejected() const { return frames_rejected_; }
  std::uint64_t frames_dropped() const { return frames_dropped_; }  // decoded, queue full
  std::uint64_t bytes_skipped() const { return bytes_skipped_; }    // outside any frame
  // Why the last frame was rejected ("" before the first rejection).
  const std::string& last_rejection() const { return last_rejection_; }
  bool in_frame() const { return state_ == State::kFrame; }

 private:
  enum class State { kHunt, kFrame };
  // A 0xFF where a payload sample belongs: a timing reference (the line was too short) or a
  // bad sample; which one, the next bytes tell.
  struct PendingReject {
    std::string too_short;   // reason if a timing reference follows
    std::string bad_sample;  // reason otherwise
  };

  void hunt(std::uint8_t byte, bool is_xy);
  void frame_byte(std::uint8_t byte, bool is_xy);
  // Pixel (x, y) of a mode-0/2 frame from its word's four samples (Cb Y0 Cr Y1), checked before.
  void store_pixel(int x, int y, const std::array<std::uint8_t, 4>& word);
  void start_frame();
  void reject(std::string reason);
  void finish_pending(bool trs_followed);
  std::optional<std::string> take_header();
  std::string where() const;

  DecoderLimits limits_;
  State state_ = State::kHunt;
  int trs_prefix_ = 0;  // bytes matched of FF 00 00 (over every byte of the stream)
  int hunt_held_ = 0;   // hunted bytes that may be the EAV of the next frame
  std::optional<PendingReject> pending_;

  // The frame in progress.
  int line_ = 0;
  std::size_t offset_ = 0;                         // byte within the line
  std::array<std::uint8_t, kAncUserWords> udw_{};  // user data values so far
  std::array<std::uint8_t, 4> word_{};             // samples of the current word
  VideoFrame frame_;

  std::deque<VideoFrame> queue_;
  std::uint64_t frames_decoded_ = 0;
  std::uint64_t frames_rejected_ = 0;
  std::uint64_t frames_dropped_ = 0;
  std::uint64_t bytes_skipped_ = 0;
  std::string last_rejection_;
};

}  // namespace stereowalk::video
