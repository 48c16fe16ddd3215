// SPDX-License-Identifier: Apache-2.0
// The BT.656-style video format (docs/video-format.md): the reference encoder's bytes, encoder /
// decoder round trips in every mode and size, and the decoder's robustness against truncation,
// bit flips, inserted and deleted bytes and garbage (each frame rejected or ignored with a reason,
// the next good frame decoded).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/test_seed.hpp"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::video {
namespace {

using Bytes = std::vector<std::uint8_t>;

FrameHeader random_header(std::mt19937_64& rng, std::uint8_t mode, int width, int height,
                          int window) {
  FrameHeader h;
  h.frame_number = static_cast<std::uint16_t>(rng());
  h.status = static_cast<std::uint8_t>(rng() & 0x7f);
  h.mode = mode;
  h.width = width;
  h.height = height;
  h.window = window;
  h.params.disp_min = static_cast<std::uint8_t>(rng() % 64);
  h.params.disp_max = static_cast<std::uint8_t>(rng() % 64);
  h.params.disp_offset = static_cast<std::uint8_t>(rng() % 64);
  h.params.uniqueness = static_cast<std::uint8_t>(rng());
  h.params.lr_max_diff = static_cast<std::uint8_t>(rng() % 64);
  h.params.reliability_min = static_cast<std::uint8_t>(rng());
  return h;
}

// Random pixels over every field's range (extremes included); the non-computed positions get
// random values too: the encoder must send BORDER there whatever the frame holds.
hls::DisparityFrame random_disparity(std::mt19937_64& rng, int w, int h) {
  hls::DisparityFrame f{Plane<std::uint16_t>(w, h), Plane<std::uint8_t>(w, h),
                        Plane<std::uint8_t>(w, h)};
  constexpr std::uint16_t kExtremeD[] = {0, 1, 1015, 1016, 1023};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      f.disparity16.at(x, y) =
          rng() % 8 == 0 ? kExtremeD[rng() % 5] : static_cast<std::uint16_t>(rng() % 1017);
      f.reliability.at(x, y) = static_cast<std::uint8_t>(rng());
      f.flags.at(x, y) = static_cast<std::uint8_t>(rng() & 0x7f);
    }
  return f;
}

Plane<std::uint8_t> random_luma(std::mt19937_64& rng, int w, int h) {
  Plane<std::uint8_t> p(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) p.at(x, y) = static_cast<std::uint8_t>(rng());
  return p;
}

// What a receiver must get back for a frame: BORDER where the engine computes nothing (mode 0),
// the pattern (mode 2), luma clamped to 1..254 (mode 1).
VideoFrame expected_frame(const VideoFrame& sent) {
  VideoFrame e;
  e.header = sent.header;
  const FrameHeader& h = sent.header;
  if (h.mode == kModeLuma) {
    e.luma = sent.luma;
    for (int y = 0; y < h.height; ++y)
      for (int x = 0; x < h.width; ++x)
        e.luma.at(x, y) = std::clamp<std::uint8_t>(e.luma.at(x, y), 1, 254);
  } else if (h.mode == kModeTestPattern) {
    e.disparity = test_pattern(h);
  } else {
    e.disparity = sent.disparity;
    for (int y = 0; y < h.height; ++y)
      for (int x = 0; x < h.width; ++x)
        if (!is_computed_pixel(h, x, y)) {
          e.disparity.disparity16.at(x, y) = 0;
          e.disparity.reliability.at(x, y) = 0;
          e.disparity.flags.at(x, y) = hls::kFlagBorder;
        }
  }
  return e;
}

VideoFrame random_frame(std::mt19937_64& rng, std::uint8_t mode, int w, int h, int window) {
  VideoFrame f;
  f.header = random_header(rng, mode, w, h, window);
  if (mode == kModeLuma) f.luma = random_luma(rng, w, h);
  if (mode == kModeDisparity) f.disparity = random_disparity(rng, w, h);
  return f;
}

// Pixels in which two frames differ (every plane), or -1 when the headers or sizes differ.
long differing_pixels(const VideoFrame& a, const VideoFrame& b) {
  if (!(a.header == b.header) || a.luma.width() != b.luma.width() ||
      a.luma.height() != b.luma.height() ||
      a.disparity.flags.width() != b.disparity.flags.width() ||
      a.disparity.flags.height() != b.disparity.flags.height())
    return -1;
  long n = 0;
  for (int y = 0; y < a.header.height; ++y)
    for (int x = 0; x < a.header.width; ++x) {
      if (a.header.mode == kModeLuma) {
        n += a.luma.at(x, y) != b.luma.at(x, y);
      } else {
        n += a.disparity.disparity16.at(x, y) != b.disparity.disparity16.at(x, y) ||
             a.disparity.reliability.at(x, y) != b.disparity.reliability.at(x, y) ||
             a.disparity.flags.at(x, y) != b.disparity.flags.at(x, y);
      }
    }
  return n;
}

void expect_same_frame(const VideoFrame& got, const VideoFrame& want) {
  EXPECT_EQ(got.header, want.header);
  EXPECT_EQ(differing_pixels(got, want), 0);
}

std::vector<VideoFrame> decode_all(Bt656Decoder& d, const Bytes& bytes) {
  d.push(bytes);
  std::vector<VideoFrame> out;
  while (auto f = d.next_frame()) out.push_back(std::move(*f));
  return out;
}

Bytes concat(const Bytes& a, const Bytes& b) {
  Bytes out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

// ---- The bytes ---------------------------------------------------------------------------------

TEST(Bt656Format, TimingCodesAreBt656) {
  EXPECT_EQ(kEavBlanking, 0xB6);
  EXPECT_EQ(kSavBlanking, 0xAB);
  EXPECT_EQ(kEavActive, 0x9D);
  EXPECT_EQ(kSavActive, 0x80);
}

// The example of docs/video-format.md, byte for byte.
TEST(Bt656Format, DocumentedExample) {
  FrameHeader h;
  h.frame_number = 0x1234;
  h.status = 0x05;
  h.mode = kModeDisparity;
  h.width = 352;
  h.height = 288;
  h.window = 9;
  h.params = hls::EngineParams::defaults();
  ASSERT_EQ(h.params, (hls::EngineParams{0, 0, 63, 22, 2, 0}));  // the example's values
  hls::DisparityFrame f{Plane<std::uint16_t>(352, 288), Plane<std::uint8_t>(352, 288),
                        Plane<std::uint8_t>(352, 288, hls::kFlagBorder)};
  // The first computed pixel (the reach of window 9 is 7): 23.5 px (376/16), reliability 0xA7.
  f.disparity16.at(7, 7) = 376;
  f.reliability.at(7, 7) = 0xA7;
  f.flags.at(7, 7) = hls::kFlagValid;
  const Bytes b = encode_frame(h, f);
  ASSERT_EQ(b.size(), frame_bytes(352, 288));
  EXPECT_EQ(b.size(), 4u * (9 + 352 + 288 * 354));
  const Bytes line0_head = {0xFF, 0x00, 0x00, 0xB6,              // EAV, V = 1
                            0x00, 0xFF, 0xFF, 0x53, 0x01, 0x15,  // ADF, DID, SDID, DC
                            0x12,                                // version 2
                            0x44, 0x34, 0x10,                    // frame 0x1234: 0x34, 0x24, 0x00
                            0x15,                                // status 5
                            0x10,                                // mode 0
                            0x70, 0x12,                          // width 352 = 96 + 2 * 128
                            0x30, 0x12,                          // height 288 = 32 + 2 * 128
                            0x19,                                // window 9
                            0x10, 0x4F,                          // disp_min 0, disp_max 63
                            0x10, 0x10, 0x26, 0x10, 0x12, 0x10, 0x10, 0x10,  // 0, 22, 2, 0
                            0x53,                                            // checksum
                            0xFF, 0x00, 0x00, 0xAB,                          // SAV, V = 1
                            0x80, 0x10, 0x80, 0x10};                         // first blanking word
  EXPECT_EQ(Bytes(b.begin(), b.begin() + static_cast<long>(line0_head.size())), line0_head);
  // Checksum: 2 + 0x34 + 0x24 + 0 + 5 + 0 + 0x60 + 2 + 0x20 + 2 + 9 + 0 + 63 + 0 + 0 + 22 + 0
  //   + 2 + 0 + 0 + 0 = 323; 323 mod 128 = 67 = 0x43 -> sample 0x53.
  const std::size_t line1 = 4 * (9 + 352);
  const Bytes line1_head = {0xFF, 0x00, 0x00, 0x9D, 0xFF, 0x00,
                            0x00, 0x80, 0x18, 0x10, 0x10, 0x10};  // EAV, SAV, BORDER pixel
  EXPECT_EQ(Bytes(b.begin() + static_cast<long>(line1), b.begin() + static_cast<long>(line1 + 12)),
            line1_head);
  // Row 7, column 7: flags 1 -> 0x11; 376 = 47 << 3 | 0 -> 0x3F; {0, 0xA} -> 0x1A; {7, 000} ->
  // 0x48.
  const std::size_t p = 4 * (9 + 352) + 7 * 4 * 354 + 8 + 7 * 4;
  EXPECT_EQ(Bytes(b.begin() + static_cast<long>(p), b.begin() + static_cast<long>(p + 4)),
            (Bytes{0x11, 0x3F, 0x1A, 0x48}));
}

TEST(Bt656Format, EveryPayloadSampleInRange) {
  std::mt19937_64 rng(stereowalk::test::test_seed(11));
  for (std::uint8_t mode : {kModeDisparity, kModeLuma, kModeTestPattern}) {
    const VideoFrame f = random_frame(rng, mode, 40, 24, 7);
    const Bytes b = encode_frame(f);
    // Every 0xFF starts a timing reference (FF 00 00 XY) or is the ANC flag's (00 FF FF).
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b[i] != 0xFF && b[i] != 0x00) continue;
      const bool trs = b[i] == 0xFF && i + 3 < b.size() && b[i + 1] == 0 && b[i + 2] == 0;
      const bool in_trs = (i >= 1 && b[i - 1] == 0xFF && b[i] == 0) ||
                          (i >= 2 && b[i - 2] == 0xFF && b[i - 1] == 0 && b[i] == 0);
      const bool adf = i >= 4 && i < 7;
      EXPECT_TRUE(trs || in_trs || adf) << "byte " << i << " mode " << int{mode};
    }
  }
}

TEST(Bt656Format, EncoderRefusesWhatTheFormatCannotCarry) {
  std::mt19937_64 rng(1);
  VideoFrame f = random_frame(rng, kModeDisparity, 40, 24, 7);
  EXPECT_NO_THROW(encode_frame(f));
  auto throws = [](const VideoFrame& g) { EXPECT_THROW(encode_frame(g), std::invalid_argument); };
  {
    VideoFrame g = f;
    g.disparity.disparity16.at(20, 10) = 1024;
    throws(g);
  }
  {
    VideoFrame g = f;
    g.disparity.flags.at(20, 10) = 0x80;
    throws(g);
  }
  {
    VideoFrame g = f;
    g.disparity.flags.at(0, 0) = 0xff;  // not computed: ignored
    EXPECT_NO_THROW(encode_frame(g));
  }
  {
    VideoFrame g = f;
    g.header.width = 41;
    throws(g);
  }
  for (auto patch :
       {+[](FrameHeader& h) { h.window = 6; }, +[](FrameHeader& h) { h.mode = 3; },
        +[](FrameHeader& h) { h.status = 0x80; }, +[](FrameHeader& h) { h.params.disp_max = 64; },
        +[](FrameHeader& h) {
          h.width = 4;
          h.window = 5;
        }}) {
    VideoFrame g = f;
    patch(g.header);
    EXPECT_TRUE(check_header(g.header).has_value());
    throws(g);
  }
  EXPECT_THROW(encode_frame(f.header, Plane<std::uint8_t>(40, 24)), std::invalid_argument);
  FrameHeader luma = f.header;
  luma.mode = kModeLuma;
  EXPECT_THROW(encode_frame(luma, f.disparity), std::invalid_argument);
  EXPECT_THROW(encode_frame(luma, Plane<std::uint8_t>(39, 24)), std::invalid_argument);
}

// ---- Round trips
// ---------------------------------------------------------------------------------

TEST(Bt656RoundTrip, EveryModeAndSize) {
  std::mt19937_64 rng(stereowalk::test::test_seed(12));
  struct Size {
    int w, h, window;
  };
  const Size sizes[] = {{5, 5, 5},    {12, 7, 7},    {40, 24, 7},
                        {33, 11, 11}, {352, 288, 7}, {129, 130, 9}};
  Bt656Decoder decoder;
  std::uint64_t frames = 0;
  for (const Size& s : sizes)
    for (std::uint8_t mode : {kModeDisparity, kModeLuma, kModeTestPattern})
      for (int rep = 0; rep < 2; ++rep) {
        const VideoFrame f = random_frame(rng, mode, s.w, s.h, s.window);
        const Bytes b = encode_frame(f);
        ASSERT_EQ(b.size(), frame_bytes(s.w, s.h));
        const auto got = decode_all(decoder, b);
        ASSERT_EQ(got.size(), 1u) << s.w << "x" << s.h << " mode " << int{mode} << ": "
                                  << decoder.last_rejection();
        expect_same_frame(got[0], expected_frame(f));
        ++frames;
      }
  EXPECT_EQ(decoder.frames_decoded(), frames);
  EXPECT_EQ(decoder.frames_rejected(), 0u);
  EXPECT_EQ(decoder.bytes_skipped(), 0u);
}

TEST(Bt656RoundTrip, AnyChunking) {
  std::mt19937_64 rng(stereowalk::test::test_seed(13));
  Bytes stream;
  std::vector<VideoFrame> sent;
  for (int i = 0; i < 6; ++i) {
    sent.push_back(random_frame(rng, static_cast<std::uint8_t>(i % 3), 21, 9, 5));
    stream = concat(stream, encode_frame(sent.back()));
  }
  Bt656Decoder d;
  std::vector<VideoFrame> got;
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min<std::size_t>(rng() % 9, stream.size() - i);
    if (n == 1)
      d.push(stream[i]);
    else
      d.push(std::span(stream).subspan(i, n));
    i += n;
    while (auto f = d.next_frame()) got.push_back(std::move(*f));
  }
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) expect_same_frame(got[i], expected_frame(sent[i]));
}

// push(span) decodes runs of pixel words at once; pushed a byte at a time the same stream goes
// through the checks of every byte. Damaged streams (bytes flipped, inserted, deleted, in
// every mode) give the same frames, counters and reasons either way.
TEST(Bt656RoundTrip, SpansDecodeAsBytesDo) {
  std::mt19937_64 rng(stereowalk::test::test_seed(31));
  for (int i = 0; i < 300; ++i) {
    Bytes stream;
    for (int k = 0; k < 3; ++k) {
      Bytes f = encode_frame(random_frame(rng, static_cast<std::uint8_t>(rng() % 3), 19, 7, 5));
      const std::size_t pos = rng() % f.size();
      switch (rng() % 4) {
        case 0: f[pos] = static_cast<std::uint8_t>(f[pos] ^ (1u << (rng() % 8))); break;
        case 1: f.insert(f.begin() + static_cast<long>(pos), static_cast<std::uint8_t>(rng())); break;
        case 2: f.erase(f.begin() + static_cast<long>(pos)); break;
        default: break;  // intact
      }
      stream = concat(stream, f);
    }
    Bt656Decoder by_span, by_byte;
    by_span.push(stream);
    for (const std::uint8_t b : stream) by_byte.push(b);
    ASSERT_EQ(by_span.frames_decoded(), by_byte.frames_decoded()) << "stream " << i;
    EXPECT_EQ(by_span.frames_rejected(), by_byte.frames_rejected()) << "stream " << i;
    EXPECT_EQ(by_span.bytes_skipped(), by_byte.bytes_skipped()) << "stream " << i;
    EXPECT_EQ(by_span.last_rejection(), by_byte.last_rejection()) << "stream " << i;
    EXPECT_EQ(by_span.in_frame(), by_byte.in_frame()) << "stream " << i;
    while (auto a = by_span.next_frame()) {
      const auto b = by_byte.next_frame();
      ASSERT_TRUE(b.has_value()) << "stream " << i;
      expect_same_frame(*a, *b);
    }
  }
}

TEST(Bt656RoundTrip, FullFieldRanges) {
  // Every disparity16, reliability and flags value, and header fields at their extremes.
  FrameHeader h;
  // Window 5 reaches 5 pixels: columns 5 .. 1028 and rows 5 .. 7 are computed.
  h.width = 1034;
  h.height = 13;
  h.window = 5;
  h.frame_number = 0xffff;
  h.status = 0x7f;
  h.params = {63, 63, 63, 255, 63, 255};
  hls::DisparityFrame f{Plane<std::uint16_t>(1034, 13), Plane<std::uint8_t>(1034, 13),
                        Plane<std::uint8_t>(1034, 13)};
  for (int x = 0; x < 1024; ++x) {
    f.disparity16.at(x + 5, 5) = static_cast<std::uint16_t>(x);
    f.reliability.at(x + 5, 6) = static_cast<std::uint8_t>(x);
    f.flags.at(x + 5, 7) = static_cast<std::uint8_t>(x & 0x7f);
  }
  VideoFrame v{h, f, {}};
  Bt656Decoder d;
  auto got = decode_all(d, encode_frame(v));
  ASSERT_EQ(got.size(), 1u) << d.last_rejection();
  expect_same_frame(got[0], expected_frame(v));
  h.frame_number = 0;
  h.status = 0;
  h.params = {0, 0, 0, 0, 0, 0};
  v.header = h;
  got = decode_all(d, encode_frame(v));
  ASSERT_EQ(got.size(), 1u) << d.last_rejection();
  expect_same_frame(got[0], expected_frame(v));
}

// ---- Robustness
// ----------------------------------------------------------------------------------

struct Damage {
  Bytes bad;        // the damaged first frame
  VideoFrame good;  // the frame after it
  Bytes good_bytes;
};

// Feeds the damaged frame and a good one; the good one must come out exactly and last. Returns
// the frames decoded before it.
std::vector<VideoFrame> feed_damaged(Bt656Decoder& d, const Bytes& bad, const VideoFrame& good) {
  const std::uint64_t rejected = d.frames_rejected();
  auto got = decode_all(d, concat(bad, encode_frame(good)));
  EXPECT_FALSE(got.empty()) << "the good frame after the damage was lost: " << d.last_rejection();
  if (got.empty()) return got;
  expect_same_frame(got.back(), expected_frame(good));
  got.pop_back();
  if (d.frames_rejected() > rejected) {
    EXPECT_FALSE(d.last_rejection().empty());
  }
  EXPECT_FALSE(d.in_frame());
  return got;
}

TEST(Bt656Robustness, TruncatedFrames) {
  std::mt19937_64 rng(stereowalk::test::test_seed(21));
  Bt656Decoder d;
  for (int i = 0; i < 300; ++i) {
    const auto mode = static_cast<std::uint8_t>(rng() % 3);
    const VideoFrame a = random_frame(rng, mode, 17, 9, 5);
    const Bytes full = encode_frame(a);
    const std::size_t cut = rng() % full.size();
    const std::uint64_t rejected = d.frames_rejected();
    const auto before = feed_damaged(d, Bytes(full.begin(), full.begin() + static_cast<long>(cut)),
                                     random_frame(rng, mode, 17, 9, 5));
    EXPECT_TRUE(before.empty());
    EXPECT_EQ(d.frames_rejected() - rejected, cut >= 4 ? 1u : 0u) << "cut at " << cut;
  }
}

TEST(Bt656Robustness, FlippedBits) {
  std::mt19937_64 rng(stereowalk::test::test_seed(22));
  Bt656Decoder d;
  int rejected = 0, decoded = 0;
  for (int i = 0; i < 1500; ++i) {
    const auto mode = static_cast<std::uint8_t>(rng() % 3);
    const VideoFrame a = random_frame(rng, mode, 17, 9, 5);
    Bytes bad = encode_frame(a);
    const int flips = i % 3 == 0 ? 1 + static_cast<int>(rng() % 8) : 1;
    for (int k = 0; k < flips; ++k)
      bad[rng() % bad.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    const std::uint64_t r0 = d.frames_rejected();
    const auto before = feed_damaged(d, bad, random_frame(rng, mode, 17, 9, 5));
    ASSERT_LE(before.size(), 1u);
    if (!before.empty()) {
      // Undetectable flips change payload only: at most one pixel per flip, never the header.
      ++decoded;
      const long diff = differing_pixels(before[0], expected_frame(a));
      EXPECT_GE(diff, 0) << "header changed by a flip";
      EXPECT_LE(diff, flips);
      EXPECT_NE(mode, kModeLuma) << "a mode-1 flip went unnoticed";
    }
    rejected += static_cast<int>(d.frames_rejected() - r0);
  }
  std::cout << rejected << " rejected, " << decoded << " decoded with flipped payload\n";
  EXPECT_GT(rejected, 500);
}

TEST(Bt656Robustness, InsertedAndDeletedBytes) {
  std::mt19937_64 rng(stereowalk::test::test_seed(23));
  Bt656Decoder d;
  for (int i = 0; i < 600; ++i) {
    const auto mode = static_cast<std::uint8_t>(rng() % 3);
    const VideoFrame a = random_frame(rng, mode, 17, 9, 5);
    Bytes bad = encode_frame(a);
    const std::size_t n = bad.size();
    const std::size_t pos = rng() % (n + 1);
    const bool insert = i % 2 == 0;
    if (insert) {
      const std::uint8_t values[] = {0x00, 0xff, 0x10, 0x80, static_cast<std::uint8_t>(rng())};
      bad.insert(bad.begin() + static_cast<long>(pos), values[rng() % 5]);
    } else {
      bad.erase(bad.begin() + static_cast<long>(std::min(pos, n - 1)));
    }
    const auto before = feed_damaged(d, bad, random_frame(rng, mode, 17, 9, 5));
    // Only an insertion before or after the frame leaves it intact. One in the last line's
    // pixels may go unnoticed (nothing follows that line to check its length: the frame is
    // complete after its last word), but it can only change that line.
    const std::size_t last_line_pixels = n - 4 * 17;
    if (insert && (pos == 0 || pos == n)) {
      ASSERT_EQ(before.size(), 1u) << "inserted at " << pos << ": " << d.last_rejection();
      expect_same_frame(before[0], expected_frame(a));
    } else if (insert && pos >= last_line_pixels && !before.empty()) {
      VideoFrame want = expected_frame(a);
      VideoFrame got = before[0];
      for (VideoFrame* f : {&want, &got})  // forget the last row
        for (int x = 0; x < 17; ++x) {
          if (mode == kModeLuma) {
            f->luma.at(x, 8) = 0;
          } else {
            f->disparity.disparity16.at(x, 8) = 0;
            f->disparity.reliability.at(x, 8) = 0;
            f->disparity.flags.at(x, 8) = 0;
          }
        }
      expect_same_frame(got, want);
    } else {
      EXPECT_TRUE(before.empty()) << (insert ? "inserted at " : "deleted at ") << pos;
    }
  }
}

TEST(Bt656Robustness, RandomGarbage) {
  std::mt19937_64 rng(stereowalk::test::test_seed(24));
  Bt656Decoder d;
  for (int i = 0; i < 100; ++i) {
    Bytes garbage(rng() % 5000);
    for (auto& b : garbage)
      b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0xff : rng() % 4 == 0 ? 0 : rng());
    const std::uint64_t skipped = d.bytes_skipped();
    const auto before =
        feed_damaged(d, garbage, random_frame(rng, static_cast<std::uint8_t>(i % 3), 17, 9, 5));
    EXPECT_TRUE(before.empty());
    // Garbage that never started a frame is skipped byte for byte.
    bool has_eav = false;
    for (std::size_t k = 0; k + 3 < garbage.size(); ++k)
      has_eav |= garbage[k] == 0xff && garbage[k + 1] == 0 && garbage[k + 2] == 0 &&
                 garbage[k + 3] == kEavBlanking;
    if (!has_eav) {
      EXPECT_EQ(d.bytes_skipped() - skipped, garbage.size());
    }
  }
  // Megabytes of noise, with timing references sprinkled in: no crash, no frame, bounded state.
  Bytes noise(4 << 20);
  for (std::size_t k = 0; k < noise.size(); ++k) noise[k] = static_cast<std::uint8_t>(rng());
  for (int k = 0; k < 20000; ++k) {
    const std::size_t at = rng() % (noise.size() - 4);
    const std::uint8_t codes[] = {kEavBlanking, kSavBlanking, kEavActive, kSavActive};
    noise[at] = 0xff;
    noise[at + 1] = 0;
    noise[at + 2] = 0;
    noise[at + 3] = codes[rng() % 4];
  }
  const std::uint64_t decoded = d.frames_decoded();
  decode_all(d, noise);
  EXPECT_EQ(d.frames_decoded(), decoded);
  EXPECT_GT(d.frames_rejected(), 1000u);
}

// ---- Reasons and counters
// ------------------------------------------------------------------------

class Bt656Reasons : public ::testing::Test {
 protected:
  static constexpr int kW = 17, kH = 9;
  Bt656Reasons() : rng_(5) {
    good_ = random_frame(rng_, kModeDisparity, kW, kH, 5);
    bytes_ = encode_frame(good_);
  }
  // Byte offset of line y's start (y >= 1) and of pixel x in it.
  static std::size_t line_at(int y) {
    return 4 * (9 + kW) + static_cast<std::size_t>(y - 1) * 4 * (kW + 2);
  }
  static std::size_t pixel_at(int x, int y) {
    return line_at(y) + 8 + 4 * static_cast<std::size_t>(x);
  }
  // Rewrites user data value i and the checksum.
  void set_udw(int i, std::uint8_t v) {
    bytes_[10 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(0x10 + v);
    unsigned sum = 0;
    for (int k = 0; k < kAncUserWords; ++k) sum += bytes_[10 + static_cast<std::size_t>(k)] - 0x10u;
    bytes_[31] = static_cast<std::uint8_t>(0x10 + (sum & 0x7f));
  }
  // Decodes the damaged bytes and a good frame; returns the rejection reason.
  std::string reason(DecoderLimits limits = {}) {
    Bt656Decoder d(limits);
    const auto before = feed_damaged(d, bytes_, good_);
    EXPECT_TRUE(before.empty());
    EXPECT_EQ(d.frames_rejected(), 1u);
    EXPECT_EQ(d.frames_decoded(), 1u);
    return d.last_rejection();
  }
  std::mt19937_64 rng_;
  VideoFrame good_;
  Bytes bytes_;
};

TEST_F(Bt656Reasons, ProtectionBits) {
  bytes_[line_at(3) + 3] = 0x9C;
  EXPECT_NE(reason().find("protection"), std::string::npos);
}
TEST_F(Bt656Reasons, PayloadRange) {
  bytes_[pixel_at(4, 3) + 1] = 0x05;
  EXPECT_NE(reason().find("outside 0x10..0x8F"), std::string::npos);
  bytes_[pixel_at(4, 3) + 1] = 0x90;
  EXPECT_NE(reason().find("outside 0x10..0x8F"), std::string::npos);
}
TEST_F(Bt656Reasons, LoneFf) {
  bytes_[pixel_at(4, 3) + 2] = 0xff;
  EXPECT_NE(reason().find("0xFF"), std::string::npos);
}
TEST_F(Bt656Reasons, Checksum) {
  bytes_[12] ^= 1;
  EXPECT_NE(reason().find("checksum"), std::string::npos);
}
TEST_F(Bt656Reasons, Did) {
  bytes_[7] = 0x54;
  EXPECT_NE(reason().find("DID"), std::string::npos);
}
TEST_F(Bt656Reasons, DataCount) {
  bytes_[9] = 0x16;
  EXPECT_NE(reason().find("DC"), std::string::npos);
}
TEST_F(Bt656Reasons, Version) {
  set_udw(0, 1);  // the format before DISP_OFFSET, UNIQUENESS and LR_MAX_DIFF
  EXPECT_NE(reason().find("version"), std::string::npos);
}
TEST_F(Bt656Reasons, Geometry) {
  set_udw(6, 3);  // width 3 < window
  set_udw(7, 0);
  EXPECT_NE(reason().find("implausible size"), std::string::npos);
}
TEST_F(Bt656Reasons, WindowAndMode) {
  set_udw(10, 6);
  EXPECT_NE(reason().find("window"), std::string::npos);
  bytes_ = encode_frame(good_);
  set_udw(5, 3);
  EXPECT_NE(reason().find("mode"), std::string::npos);
}
TEST_F(Bt656Reasons, SixBitParametersOutOfRange) {
  set_udw(13, 64);  // DISP_OFFSET 64
  EXPECT_NE(reason().find("DISP_OFFSET = 64"), std::string::npos);
  bytes_ = encode_frame(good_);
  set_udw(18, 1);  // LR_MAX_DIFF 128 + v
  EXPECT_NE(reason().find("LR_MAX_DIFF"), std::string::npos);
}
TEST_F(Bt656Reasons, SizeAboveTheLimit) {
  set_udw(6, 100);  // width 100, above the limit 50 (the good frame is 17 wide)
  EXPECT_NE(reason({50, 2048, 4}).find("implausible size"), std::string::npos);
}
TEST_F(Bt656Reasons, LineTooShort) {
  bytes_.erase(bytes_.begin() + static_cast<long>(pixel_at(3, 4)),
               bytes_.begin() + static_cast<long>(pixel_at(4, 4)));
  EXPECT_NE(reason().find("line 4 too short"), std::string::npos);
}
TEST_F(Bt656Reasons, LineTooLong) {
  const Bytes word = {0x10, 0x10, 0x10, 0x10};
  bytes_.insert(bytes_.begin() + static_cast<long>(line_at(5)), word.begin(), word.end());
  EXPECT_NE(reason().find("line 4 too long"), std::string::npos);
}
TEST_F(Bt656Reasons, GarbageBetweenEavAndSav) {
  const Bytes word = {0x80, 0x10, 0x80, 0x10};
  bytes_.insert(bytes_.begin() + static_cast<long>(line_at(2) + 4), word.begin(), word.end());
  EXPECT_NE(reason().find("between EAV and SAV"), std::string::npos);
}
TEST_F(Bt656Reasons, TooFewLines) {
  bytes_.resize(line_at(6));
  EXPECT_NE(reason().find("too few lines"), std::string::npos);
}
TEST_F(Bt656Reasons, Y1LowBits) {
  bytes_[pixel_at(8, 4) + 3] |= 1;
  EXPECT_NE(reason().find("low bits"), std::string::npos);
}
TEST_F(Bt656Reasons, BlankingWord) {
  bytes_[4 * (9 + 3)] = 0x81;
  EXPECT_NE(reason().find("blanking"), std::string::npos);
}
TEST_F(Bt656Reasons, Mode1Words) {
  good_ = random_frame(rng_, kModeLuma, kW, kH, 5);
  bytes_ = encode_frame(good_);
  bytes_[pixel_at(2, 2)] = 0x81;
  EXPECT_NE(reason().find("chroma"), std::string::npos);
  bytes_ = encode_frame(good_);
  bytes_[pixel_at(2, 2) + 3] = bytes_[pixel_at(2, 2) + 1] == 0x20 ? 0x21 : 0x20;
  EXPECT_NE(reason().find("differs from Y0"), std::string::npos);
}
TEST_F(Bt656Reasons, EndOfStream) {
  Bt656Decoder d;
  d.push(std::span(bytes_).first(line_at(3) + 20));
  EXPECT_TRUE(d.in_frame());
  d.end_of_stream();
  EXPECT_FALSE(d.in_frame());
  EXPECT_EQ(d.frames_rejected(), 1u);
  EXPECT_NE(d.last_rejection().find("stream ended"), std::string::npos);
}

TEST(Bt656Counters, DecodedRejectedSkippedDropped) {
  std::mt19937_64 rng(stereowalk::test::test_seed(31));
  Bt656Decoder d({2048, 2048, 2});
  EXPECT_EQ(d.last_rejection(), "");
  const Bytes garbage = {0x12, 0xff, 0x00, 0x34, 0xff, 0x00, 0x00, 0x9d, 0x56};
  Bytes stream = garbage;
  std::vector<VideoFrame> sent;
  for (int i = 0; i < 5; ++i) {
    sent.push_back(random_frame(rng, static_cast<std::uint8_t>(i % 3), 12, 8, 5));
    stream = concat(stream, encode_frame(sent.back()));
  }
  const Bytes cut = encode_frame(random_frame(rng, kModeLuma, 12, 8, 5));
  stream.insert(stream.end(), cut.begin(), cut.begin() + 100);
  stream = concat(stream, garbage);
  d.push(stream);
  d.end_of_stream();
  EXPECT_EQ(d.frames_decoded(), 5u);
  EXPECT_EQ(d.frames_dropped(), 3u);
  EXPECT_EQ(d.frames_rejected(), 1u);
  EXPECT_EQ(d.bytes_skipped(), 2 * garbage.size());
  ASSERT_EQ(d.frames_queued(), 2u);
  expect_same_frame(*d.next_frame(), expected_frame(sent[3]));
  expect_same_frame(*d.next_frame(), expected_frame(sent[4]));
  EXPECT_FALSE(d.next_frame().has_value());
}

}  // namespace
}  // namespace stereowalk::video
