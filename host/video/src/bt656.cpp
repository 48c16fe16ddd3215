// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/video/bt656.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace stereowalk::video {
namespace {

constexpr std::uint8_t kBlankChroma = 0x80;
constexpr std::uint8_t kBlankLuma = 0x10;
constexpr std::uint8_t kAncDataCount = kAncUserWords;
constexpr std::array<std::uint8_t, 6> kAncPreamble = {0x00,    0xff,     0xff,
                                                      kAncDid, kAncSdid, kAncDataCount};
constexpr std::size_t kAncBytes = kAncPreamble.size() + kAncUserWords + 1;  // + checksum: 28
constexpr std::size_t kLine0AncBegin = 4;                                   // after the EAV
constexpr std::size_t kLine0SavBegin = kLine0AncBegin + kAncBytes;          // 32
constexpr std::size_t kLine0BlankBegin = kLine0SavBegin + 4;                // 36
constexpr std::size_t kLinePixelBegin = 8;                                  // EAV, SAV

constexpr std::uint8_t payload(unsigned v) {
  return static_cast<std::uint8_t>(kPayloadMin + (v & 0x7f));
}
constexpr bool is_payload(std::uint8_t b) { return b >= kPayloadMin && b <= kPayloadMax; }

std::string hex(unsigned byte) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", byte & 0xffu);
  return buf;
}

// The 21 user data values of the frame header packet, in order.
std::array<std::uint8_t, kAncUserWords> user_words(const FrameHeader& h) {
  const auto lo7 = [](unsigned v) { return static_cast<std::uint8_t>(v & 0x7f); };
  const auto hi = [](unsigned v) { return static_cast<std::uint8_t>((v >> 7) & 0x7f); };
  const unsigned n = h.frame_number;
  const auto w = static_cast<unsigned>(h.width);
  const auto ht = static_cast<unsigned>(h.height);
  const hls::EngineParams& p = h.params;
  // One line per field (UDW 0, 1-3, 4, 5, 6-7, 8-9, 10, 11, 12, 13-14, 15-16, 17-18, 19-20).
  // clang-format off
  return {kFormatVersion,
          lo7(n), hi(n), static_cast<std::uint8_t>(n >> 14),
          lo7(h.status),
          h.mode,
          lo7(w), hi(w),
          lo7(ht), hi(ht),
          static_cast<std::uint8_t>(h.window),
          p.disp_min,
          p.disp_max,
          lo7(p.disp_offset), hi(p.disp_offset),
          lo7(p.uniqueness), hi(p.uniqueness),
          lo7(p.lr_max_diff), hi(p.lr_max_diff),
          lo7(p.reliability_min), hi(p.reliability_min)};
  // clang-format on
}

std::uint8_t checksum(const std::array<std::uint8_t, kAncUserWords>& v) {
  unsigned sum = 0;
  for (std::uint8_t x : v) sum += x;
  return static_cast<std::uint8_t>(sum & 0x7f);
}

class Writer {
 public:
  explicit Writer(const FrameHeader& h) { out_.reserve(frame_bytes(h.width, h.height)); }
  void word(std::uint8_t s0, std::uint8_t s1, std::uint8_t s2, std::uint8_t s3) {
    out_.insert(out_.end(), {s0, s1, s2, s3});
  }
  void timing(std::uint8_t xy) { word(0xff, 0x00, 0x00, xy); }
  void pixel(unsigned disparity16, unsigned reliability, unsigned flags) {
    word(payload(flags), payload(disparity16 >> 3),
         payload((disparity16 & 7) << 4 | reliability >> 4), payload((reliability & 15) << 3));
  }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

// Line 0 and the active lines, `pixel(writer, x, y)` writing each pixel word.
template <class PixelFn>
std::vector<std::uint8_t> encode(const FrameHeader& h, PixelFn&& pixel) {
  Writer out(h);
  out.timing(kEavBlanking);
  std::vector<std::uint8_t> anc(kAncPreamble.begin(), kAncPreamble.end());
  const auto v = user_words(h);
  for (std::uint8_t x : v) anc.push_back(payload(x));
  anc.push_back(payload(checksum(v)));
  for (std::size_t i = 0; i < anc.size(); i += 4)
    out.word(anc[i], anc[i + 1], anc[i + 2], anc[i + 3]);
  out.timing(kSavBlanking);
  for (int x = 0; x < h.width; ++x) out.word(kBlankChroma, kBlankLuma, kBlankChroma, kBlankLuma);
  for (int y = 0; y < h.height; ++y) {
    out.timing(kEavActive);
    out.timing(kSavActive);
    for (int x = 0; x < h.width; ++x) pixel(out, x, y);
  }
  return out.take();
}

void require_header(const FrameHeader& h) {
  if (auto problem = check_header(h)) throw std::invalid_argument("encode_frame: " + *problem);
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

std::optional<std::string> check_header(const FrameHeader& h) {
  if (h.mode > kModeTestPattern)
    return "output mode " + std::to_string(h.mode) + " does not exist (0, 1 or 2)";
  if (h.status > 0x7f) return "status " + hex(h.status) + " has bit 7 set (7 bits are sent)";
  if (!hls::is_supported_window(h.window))
    return "window " + std::to_string(h.window) + " is not supported (5, 7, 9 or 11)";
  if (h.width < h.window || h.height < h.window || h.width > kMaxDimension ||
      h.height > kMaxDimension)
    return "size " + size_text(h.width, h.height) + " is outside " + std::to_string(h.window) +
           " .. " + std::to_string(kMaxDimension) + " per side";
  if (h.params.disp_min > kMaxDispRegister || h.params.disp_max > kMaxDispRegister)
    return "disparity range " + std::to_string(h.params.disp_min) + ".." +
           std::to_string(h.params.disp_max) + " does not fit 6 bits";
  if (h.params.disp_offset > kMaxDispRegister || h.params.lr_max_diff > kMaxDispRegister)
    return "DISP_OFFSET " + std::to_string(h.params.disp_offset) + " or LR_MAX_DIFF " +
           std::to_string(h.params.lr_max_diff) + " does not fit 6 bits";
  return std::nullopt;
}

hls::DisparityFrame test_pattern(const FrameHeader& h) {
  hls::DisparityFrame f{Plane<std::uint16_t>(h.width, h.height),
                        Plane<std::uint8_t>(h.width, h.height),
                        Plane<std::uint8_t>(h.width, h.height)};
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x) {
      f.disparity16.at(x, y) = static_cast<std::uint16_t>((x + 2 * y + h.frame_number) & 1023);
      f.reliability.at(x, y) = static_cast<std::uint8_t>((x ^ y) & 255);
      f.flags.at(x, y) = static_cast<std::uint8_t>((y + h.frame_number) & 127);
    }
  return f;
}

std::vector<std::uint8_t> encode_frame(const FrameHeader& h, const hls::DisparityFrame& frame) {
  require_header(h);
  if (h.mode == kModeLuma)
    throw std::invalid_argument("encode_frame: a mode-1 (luma) frame needs the luma plane");
  if (h.mode == kModeTestPattern) {
    const hls::DisparityFrame p = test_pattern(h);
    return encode(h, [&](Writer& out, int x, int y) {
      out.pixel(p.disparity16.at(x, y), p.reliability.at(x, y), p.flags.at(x, y));
    });
  }
  for (const auto* plane : {&frame.reliability, &frame.flags})
    if (plane->width() != h.width || plane->height() != h.height)
      throw std::invalid_argument("encode_frame: frame is " +
                                  size_text(plane->width(), plane->height()) + ", header says " +
                                  size_text(h.width, h.height));
  if (frame.disparity16.width() != h.width || frame.disparity16.height() != h.height)
    throw std::invalid_argument("encode_frame: disparity plane is " +
                                size_text(frame.disparity16.width(), frame.disparity16.height()) +
                                ", header says " + size_text(h.width, h.height));
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x) {
      if (!is_computed_pixel(h, x, y)) continue;
      if (frame.disparity16.at(x, y) > kMaxDisparity16 || frame.flags.at(x, y) > kMaxFlagValue)
        throw std::invalid_argument(
            "encode_frame: pixel (" + std::to_string(x) + "," + std::to_string(y) +
            ") has disparity16 " + std::to_string(frame.disparity16.at(x, y)) + ", flags " +
            hex(frame.flags.at(x, y)) + ": the format carries 10 and 7 bits");
    }
  return encode(h, [&](Writer& out, int x, int y) {
    if (is_computed_pixel(h, x, y))
      out.pixel(frame.disparity16.at(x, y), frame.reliability.at(x, y), frame.flags.at(x, y));
    else
      out.pixel(0, 0, hls::kFlagBorder);
  });
}

std::vector<std::uint8_t> encode_frame(const FrameHeader& h, const Plane<std::uint8_t>& luma) {
  require_header(h);
  if (h.mode == kModeDisparity)
    throw std::invalid_argument("encode_frame: a mode-0 (disparity) frame needs a DisparityFrame");
  if (h.mode == kModeTestPattern) return encode_frame(h, hls::DisparityFrame{});
  if (luma.width() != h.width || luma.height() != h.height)
    throw std::invalid_argument("encode_frame: luma is " + size_text(luma.width(), luma.height()) +
                                ", header says " + size_text(h.width, h.height));
  return encode(h, [&](Writer& out, int x, int y) {
    const auto l = std::clamp<std::uint8_t>(luma.at(x, y), 1, 254);
    out.word(kBlankChroma, l, kBlankChroma, l);
  });
}

std::vector<std::uint8_t> encode_frame(const VideoFrame& frame) {
  if (frame.header.mode == kModeLuma) return encode_frame(frame.header, frame.luma);
  return encode_frame(frame.header, frame.disparity);
}

// ---- Decoder
// -------------------------------------------------------------------------------------

Bt656Decoder::Bt656Decoder(DecoderLimits limits) : limits_(limits) {
  if (limits_.max_width < 1 || limits_.max_height < 1 || limits_.max_queued_frames < 1)
    throw std::invalid_argument("Bt656Decoder: limits must be at least 1");
}

void Bt656Decoder::push(std::span<const std::uint8_t> bytes) {
  std::size_t i = 0;
  while (i < bytes.size()) {
    // A run of whole pixel words inside an active line (modes 0 and 2) whose samples are all
    // payload, Y1's low bits clear: decoded a word at a time, with the state frame_byte would
    // leave (payload is never 00 or FF, so no timing reference starts in it). The line's last
    // word, and anything else, goes through frame_byte, which checks and reports.
    if (state_ == State::kFrame && line_ > 0 && frame_.header.mode != kModeLuma &&
        trs_prefix_ == 0 && offset_ >= kLinePixelBegin &&
        (offset_ - kLinePixelBegin) % 4 == 0) {
      const std::size_t line_end =
          kLinePixelBegin + 4 * static_cast<std::size_t>(frame_.header.width);
      const int y = line_ - 1;
      while (i + 4 <= bytes.size() && offset_ + 4 < line_end) {
        const std::uint8_t b0 = bytes[i], b1 = bytes[i + 1], b2 = bytes[i + 2], b3 = bytes[i + 3];
        if (!is_payload(b0) || !is_payload(b1) || !is_payload(b2) || !is_payload(b3) ||
            ((b3 - kPayloadMin) & 7) != 0)
          break;
        word_ = {b0, b1, b2, b3};
        store_pixel(static_cast<int>((offset_ - kLinePixelBegin) / 4), y, word_);
        offset_ += 4;
        i += 4;
      }
      if (i >= bytes.size()) break;
    }
    push(bytes[i]);
    ++i;
  }
}

void Bt656Decoder::push(std::uint8_t b) {
  // The timing reference detector runs on every byte: payload never holds 0x00 or 0xFF, and the
  // ANC data flag 00 FF FF is followed by the DID, so FF 00 00 only ever starts a timing code.
  const bool is_xy = trs_prefix_ == 3;
  if (is_xy || b == 0xff)
    trs_prefix_ = b == 0xff ? 1 : 0;
  else if (b == 0x00 && (trs_prefix_ == 1 || trs_prefix_ == 2))
    ++trs_prefix_;
  else
    trs_prefix_ = 0;
  if (state_ == State::kFrame)
    frame_byte(b, is_xy);
  else
    hunt(b, is_xy);
}

void Bt656Decoder::end_of_stream() {
  if (state_ == State::kFrame) reject("stream ended at " + where());
  if (pending_) finish_pending(false);
  bytes_skipped_ += static_cast<std::uint64_t>(hunt_held_);
  hunt_held_ = 0;
  trs_prefix_ = 0;
}

std::optional<VideoFrame> Bt656Decoder::next_frame() {
  if (queue_.empty()) return std::nullopt;
  VideoFrame f = std::move(queue_.front());
  queue_.pop_front();
  return f;
}

// Outside frames: wait for an EAV with V = 1. Bytes that may be that EAV's first three are held
// back from the skipped count until the code byte decides.
void Bt656Decoder::hunt(std::uint8_t b, bool is_xy) {
  if (is_xy) {
    if (pending_) finish_pending(true);
    if (b == kEavBlanking) {
      hunt_held_ = 0;
      start_frame();
      return;
    }
    bytes_skipped_ += static_cast<std::uint64_t>(hunt_held_) + (b == 0xff ? 0 : 1);
    hunt_held_ = b == 0xff ? 1 : 0;
    return;
  }
  if (trs_prefix_ == 0) {
    if (pending_) finish_pending(false);
    bytes_skipped_ += static_cast<std::uint64_t>(hunt_held_) + 1;
    hunt_held_ = 0;
  } else if (trs_prefix_ == 1) {  // an FF: a new candidate
    if (pending_ && hunt_held_ > 0) finish_pending(false);
    bytes_skipped_ += static_cast<std::uint64_t>(hunt_held_);
    hunt_held_ = 1;
  } else {
    ++hunt_held_;
  }
}

void Bt656Decoder::start_frame() {
  state_ = State::kFrame;
  line_ = 0;
  offset_ = kLine0AncBegin;
  frame_ = VideoFrame{};
}

void Bt656Decoder::reject(std::string reason) {
  ++frames_rejected_;
  last_rejection_ = std::move(reason);
  state_ = State::kHunt;
  frame_ = VideoFrame{};  // frees the planes
}

void Bt656Decoder::finish_pending(bool trs_followed) {
  PendingReject p = std::move(*pending_);
  pending_.reset();
  reject(trs_followed ? std::move(p.too_short) : std::move(p.bad_sample));
}

// The complete header packet: checks it and allocates the frame.
std::optional<std::string> Bt656Decoder::take_header() {
  const auto& v = udw_;
  if (v[0] != kFormatVersion)
    return "header: format version " + std::to_string(v[0]) + " (this decoder reads " +
           std::to_string(kFormatVersion) + ")";
  FrameHeader h;
  if (v[3] > 3) return "header: frame number does not fit 16 bits";
  h.frame_number = static_cast<std::uint16_t>(v[1] | unsigned{v[2]} << 7 | unsigned{v[3]} << 14);
  h.status = v[4];
  if (v[5] > kModeTestPattern)
    return "header: output mode " + std::to_string(v[5]) + " does not exist";
  h.mode = v[5];
  h.width = static_cast<int>(v[6] | unsigned{v[7]} << 7);
  h.height = static_cast<int>(v[8] | unsigned{v[9]} << 7);
  h.window = v[10];
  if (!hls::is_supported_window(h.window))
    return "header: implausible window " + std::to_string(h.window);
  if (h.width < h.window || h.height < h.window || h.width > limits_.max_width ||
      h.height > limits_.max_height)
    return "header: implausible size " + size_text(h.width, h.height) + " (window " +
           std::to_string(h.window) + ", limit " +
           size_text(limits_.max_width, limits_.max_height) + ")";
  if (v[11] > kMaxDispRegister || v[12] > kMaxDispRegister)
    return "header: disparity range " + std::to_string(v[11]) + ".." + std::to_string(v[12]) +
           " does not fit 6 bits";
  h.params.disp_min = v[11];
  h.params.disp_max = v[12];
  std::uint8_t* const fields[] = {&h.params.disp_offset, &h.params.uniqueness,
                                  &h.params.lr_max_diff, &h.params.reliability_min};
  const char* const names[] = {"DISP_OFFSET", "UNIQUENESS", "LR_MAX_DIFF", "RELIABILITY_MIN"};
  const unsigned limits[] = {kMaxDispRegister, 255, kMaxDispRegister, 255};
  for (int k = 0; k < 4; ++k) {
    const int i = 13 + 2 * k;
    const unsigned value = v[i] | unsigned{v[i + 1]} << 7;
    if (v[i + 1] > 1 || value > limits[k])
      return std::string("header: ") + names[k] + " = " + std::to_string(value) +
             " is outside 0.." + std::to_string(limits[k]);
    *fields[k] = static_cast<std::uint8_t>(value);
  }
  frame_.header = h;
  if (h.mode == kModeLuma) {
    frame_.luma = Plane<std::uint8_t>(h.width, h.height);
  } else {
    frame_.disparity = hls::DisparityFrame{Plane<std::uint16_t>(h.width, h.height),
                                           Plane<std::uint8_t>(h.width, h.height),
                                           Plane<std::uint8_t>(h.width, h.height),
                                           h.params.disp_offset};
  }
  return std::nullopt;
}

std::string Bt656Decoder::where() const {
  const std::size_t begin = line_ == 0 ? kLine0BlankBegin : kLinePixelBegin;
  if (offset_ < begin) return "line " + std::to_string(line_) + " byte " + std::to_string(offset_);
  return "line " + std::to_string(line_) + " word " + std::to_string((offset_ - begin) / 4) +
         " of " + std::to_string(frame_.header.width);
}

void Bt656Decoder::store_pixel(int x, int y, const std::array<std::uint8_t, 4>& word) {
  const unsigned cb = word[0] - kPayloadMin, y0 = word[1] - kPayloadMin,
                 cr = word[2] - kPayloadMin, y1 = word[3] - kPayloadMin;
  frame_.disparity.disparity16.at(x, y) = static_cast<std::uint16_t>(y0 << 3 | cr >> 4);
  frame_.disparity.reliability.at(x, y) = static_cast<std::uint8_t>((cr & 15) << 4 | y1 >> 3);
  frame_.disparity.flags.at(x, y) = static_cast<std::uint8_t>(cb);
}

void Bt656Decoder::frame_byte(std::uint8_t b, bool is_xy) {
  enum class Verdict { kOk, kBad, kFf };
  std::string reason;
  // An unexpected FF: either a timing reference (the line ends early) or a bad sample.
  std::string too_short;
  const auto bad = [&](std::string r) {
    reason = std::move(r);
    return Verdict::kBad;
  };
  const auto sample_problem = [&](const char* what) {
    return bad(where() + ": " + what + " sample " + hex(b) + " outside 0x10..0x8F");
  };
  const int width = frame_.header.width;
  const std::size_t o = offset_;

  // A timing reference at offset `at` of this line, code byte `want`.
  const auto timing = [&](std::size_t at, std::uint8_t want, const char* what) -> Verdict {
    const std::size_t k = o - at;
    if (k == 0) {
      if (b == 0xff) return Verdict::kOk;
      const std::string before =
          line_ == 0 ? std::string("ANC packet too long")
          : at == 0  ? "line " + std::to_string(line_ - 1) + " too long or garbage between lines"
                     : std::string("garbage between EAV and SAV");
      return bad("line " + std::to_string(line_) + ": byte " + hex(b) + " where the " + what +
                 " belongs (" + before + ")");
    }
    if (k < 3)
      return b == 0x00 ? Verdict::kOk
                       : bad("line " + std::to_string(line_) + ": broken timing reference (" +
                             what + ")");
    const bool f = (b >> 6) & 1, v = (b >> 5) & 1, h = (b >> 4) & 1;
    const unsigned prot = (v ^ h) << 3 | (f ^ h) << 2 | (f ^ v) << 1 | (f ^ v ^ h);
    if ((b & 0x80) == 0 || (b & 0x0f) != prot)
      return bad("line " + std::to_string(line_) + ": bad protection bits in timing code " +
                 hex(b) + " (" + what + ")");
    if (f) return bad("line " + std::to_string(line_) + ": F = 1 in timing code " + hex(b));
    if (b == want) return Verdict::kOk;
    if (b == kEavBlanking)
      return bad("too few lines: the next line 0 after " + std::to_string(std::max(line_ - 1, 0)) +
                 " of " + std::to_string(frame_.header.height) + " lines");
    return bad("line " + std::to_string(line_) + ": timing code " + hex(b) + " where the " + what +
               " (" + hex(want) + ") belongs");
  };

  Verdict verdict = Verdict::kOk;
  if (is_xy && !((line_ == 0 && o == kLine0SavBegin + 3) || (line_ > 0 && (o == 3 || o == 7)))) {
    // Cannot happen (the FF before it would have ended the frame); kept as a safety net.
    verdict = bad(where() + ": unexpected timing reference");
  } else if (line_ == 0 && o < kLine0SavBegin) {
    const std::size_t i = o - kLine0AncBegin;
    if (i < kAncPreamble.size()) {
      if (b != kAncPreamble[i]) {
        verdict = b == 0xff ? Verdict::kFf
                            : bad("ANC packet: byte " + std::to_string(i) + " is " + hex(b) +
                                  ", expected " + hex(kAncPreamble[i]) +
                                  (i < 3    ? " (data flag)"
                                   : i == 3 ? " (DID)"
                                   : i == 4 ? " (SDID)"
                                            : " (DC)"));
        too_short = "line 0: ANC packet cut short by a timing reference";
      }
    } else if (b == 0xff) {
      verdict = Verdict::kFf;
      too_short = "line 0: ANC packet cut short by a timing reference";
    } else if (!is_payload(b)) {
      verdict =
          bad("ANC packet: byte " + std::to_string(i) + " is " + hex(b) + ", outside 0x10..0x8F");
    } else if (i < kAncPreamble.size() + kAncUserWords) {
      udw_[i - kAncPreamble.size()] = static_cast<std::uint8_t>(b - kPayloadMin);
    } else {
      const std::uint8_t want = checksum(udw_);
      if (b - kPayloadMin != want)
        verdict = bad("ANC packet: checksum " + hex(b) + ", expected " + hex(payload(want)));
      else if (auto problem = take_header())
        verdict = bad(std::move(*problem));
    }
  } else if (line_ == 0 && o < kLine0BlankBegin) {
    verdict = timing(kLine0SavBegin, kSavBlanking, "SAV of line 0");
  } else if (line_ > 0 && o < 4) {
    verdict = timing(0, kEavActive, "EAV");
  } else if (line_ > 0 && o < kLinePixelBegin) {
    verdict = timing(4, kSavActive, "SAV");
  } else {
    // A sample of a blanking or pixel word.
    const std::size_t begin = line_ == 0 ? kLine0BlankBegin : kLinePixelBegin;
    const std::size_t k = (o - begin) % 4;
    word_[k] = b;
    const std::uint8_t mode = frame_.header.mode;
    if (b == 0xff) {
      verdict = Verdict::kFf;
      too_short = "line " + std::to_string(line_) + " too short: a timing reference after " +
                  std::to_string((o - begin) / 4) + " of " + std::to_string(width) + " words";
    } else if (line_ == 0) {
      const std::uint8_t want = k % 2 == 0 ? kBlankChroma : kBlankLuma;
      if (b != want)
        verdict = bad(where() + ": blanking sample " + hex(b) + ", expected " + hex(want));
    } else if (mode == kModeLuma) {
      if (k % 2 == 0 && b != kBlankChroma)
        verdict = bad(where() + ": mode 1 chroma sample " + hex(b) + ", must be 0x80");
      else if (b == 0x00)
        verdict = bad(where() + ": luma sample 0x00");
      else if (k == 3 && b != word_[1])
        verdict = bad(where() + ": mode 1 Y1 " + hex(b) + " differs from Y0 " + hex(word_[1]));
    } else if (!is_payload(b)) {
      verdict = sample_problem(k == 0 ? "Cb" : k == 1 ? "Y0" : k == 2 ? "Cr" : "Y1");
    } else if (k == 3 && ((b - kPayloadMin) & 7) != 0) {
      verdict = bad(where() + ": Y1 sample " + hex(b) + " has non-zero low bits");
    }
    if (verdict == Verdict::kOk && k == 3 && line_ > 0) {
      const int x = static_cast<int>((o - begin) / 4);
      const int y = line_ - 1;
      if (mode == kModeLuma) {
        frame_.luma.at(x, y) = word_[1];
      } else {
        store_pixel(x, y, word_);
      }
    }
  }

  if (verdict == Verdict::kBad) {
    reject(std::move(reason));
    hunt(b, is_xy);
    return;
  }
  if (verdict == Verdict::kFf) {
    pending_ =
        PendingReject{std::move(too_short), where() + ": sample 0xFF (not a timing reference)"};
    state_ = State::kHunt;
    frame_ = VideoFrame{};
    hunt_held_ = 0;
    hunt(b, is_xy);
    return;
  }

  ++offset_;
  const auto w = static_cast<std::size_t>(width);
  const std::size_t line_end = line_ == 0 ? kLine0BlankBegin + 4 * w : kLinePixelBegin + 4 * w;
  if (offset_ < line_end) return;
  if (line_ == frame_.header.height) {
    ++frames_decoded_;
    if (queue_.size() >= limits_.max_queued_frames) {
      queue_.pop_front();
      ++frames_dropped_;
    }
    queue_.push_back(std::move(frame_));
    frame_ = VideoFrame{};
    state_ = State::kHunt;
    hunt_held_ = 0;
    return;
  }
  ++line_;
  offset_ = 0;
}

}  // namespace stereowalk::video
