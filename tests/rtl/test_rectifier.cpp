// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_rectifier.sv against hls::rectify, pixel for pixel and both cameras: random images
// through identity, smooth, shifted and garbage maps written byte by byte through the map port
// in random order (and while frames run, into the back buffer), swapped at frame starts;
// random camera gaps and output stalls; back-to-back frames, pass-through frames between
// rectified ones, frames broken mid-way (frame start, short line, long line) and abandoned.
// The testbench keeps its own model of the two map buffers, the active one and the pending
// swap, and checks every output frame against the image the model predicts for it. Frame size
// and band: the -G parameters of the verilated module (STEREOWALK_TB_*).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <iostream>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_rectifier.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/fixed_point.hpp"
#include "stereowalk/hls/rectify.hpp"

namespace {

namespace hls = stereowalk::hls;
using Image = stereowalk::Plane<std::uint8_t>;
using stereowalk::rtl_test::Sim;

constexpr int kWidth = STEREOWALK_TB_WIDTH;
constexpr int kHeight = STEREOWALK_TB_HEIGHT;
constexpr int kBand = STEREOWALK_TB_BAND_ROWS;
constexpr int kReach = hls::rect_band_reach(kBand);
constexpr int kMapBytes = 1 << 13;
const int kCols = hls::rect_grid_nodes(kWidth);
const int kRows = hls::rect_grid_nodes(kHeight);

// ---- Images and maps --------------------------------------------------------------------------

Image noise_image(std::mt19937_64& rng) {
  Image im(kWidth, kHeight);
  for (std::size_t i = 0; i < im.size(); ++i) im.data()[i] = static_cast<std::uint8_t>(rng());
  return im;
}

// Smooth random texture (so that bilinear sampling is not all noise) with some saturation.
Image textured_image(std::mt19937_64& rng) {
  Image im(kWidth, kHeight);
  std::uniform_int_distribution<int> pix(-40, 295);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const int left = x > 0 ? im.at(x - 1, y) : 128, up = y > 0 ? im.at(x, y - 1) : 128;
      im.at(x, y) = static_cast<std::uint8_t>(std::clamp((pix(rng) + left + 2 * up) / 4 +
                                                             static_cast<int>(rng() % 9) - 4,
                                                         0, 255));
    }
  return im;
}

hls::RectifyGrid shifted(int dx, int dy) {
  hls::RectifyGrid g = hls::RectifyGrid::identity(kWidth, kHeight);
  for (auto& v : g.source_x) v = static_cast<std::int16_t>(v + dx * hls::kRectCoordOne);
  for (auto& v : g.source_y) v = static_cast<std::int16_t>(v + dy * hls::kRectCoordOne);
  return g;
}

// Identity plus a smooth random displacement within +-`amp` px horizontally and +-`vamp`
// vertically (sub-pixel), so most samples stay inside the band and some columns clamp.
hls::RectifyGrid smooth_grid(std::mt19937_64& rng, double amp, double vamp) {
  hls::RectifyGrid g = hls::RectifyGrid::identity(kWidth, kHeight);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double ax = amp * u(rng), bx = amp * u(rng), ay = vamp * u(rng), by = vamp * u(rng);
  const double phase = 3.0 * u(rng);
  for (int gy = 0; gy < g.rows; ++gy)
    for (int gx = 0; gx < g.columns; ++gx) {
      const double tx = static_cast<double>(gx) / g.columns, ty = static_cast<double>(gy) / g.rows;
      const double dx = ax * std::sin(3.1 * tx + phase) + bx * (ty - 0.5) + 0.3 * u(rng);
      const double dy = ay * std::cos(2.3 * tx + phase) + by * (tx - 0.5) + 0.3 * u(rng);
      const int i = gy * g.columns + gx;
      g.source_x[i] = static_cast<std::int16_t>(g.source_x[i] + std::lround(dx * 64));
      g.source_y[i] = static_cast<std::int16_t>(g.source_y[i] + std::lround(dy * 64));
    }
  return g;
}

hls::RectifyGrid garbage_grid(std::mt19937_64& rng) {
  hls::RectifyGrid g = hls::RectifyGrid::identity(kWidth, kHeight);
  for (auto& v : g.source_x) v = static_cast<std::int16_t>(rng());
  for (auto& v : g.source_y) v = static_cast<std::int16_t>(rng());
  // A few nodes at the extremes.
  g.source_x[0] = INT16_MIN;
  g.source_y[0] = INT16_MAX;
  g.source_x[g.source_x.size() - 1] = INT16_MAX;
  g.source_y[g.source_y.size() - 1] = INT16_MIN;
  return g;
}

// The map RAM bytes of a stereo map (in-grid nodes only), in address order.
std::vector<std::pair<int, std::uint8_t>> map_bytes(const hls::StereoRectifyMap& m) {
  std::vector<std::pair<int, std::uint8_t>> out;
  for (int gy = 0; gy < kRows; ++gy)
    for (int gx = 0; gx < kCols; ++gx) {
      const int a = hls::rect_map_address(gx, gy);
      const std::array<std::int16_t, 4> v = {m.left.x_at(gx, gy), m.left.y_at(gx, gy),
                                             m.right.x_at(gx, gy), m.right.y_at(gx, gy)};
      for (int k = 0; k < 4; ++k) {
        const auto u = static_cast<std::uint16_t>(v[k]);
        out.emplace_back(a + 2 * k, static_cast<std::uint8_t>(u & 0xff));
        out.emplace_back(a + 2 * k + 1, static_cast<std::uint8_t>(u >> 8));
      }
    }
  return out;
}

// ---- The bench --------------------------------------------------------------------------------

struct Beat {
  bool fs = false, ls = false;
  std::uint8_t left = 0, right = 0;
  bool enable = true;
  int frame = -1;         // index into the plans, -1 for garbage
  bool abandon = false;   // raise abandon_i (one clock) when this beat comes up
};

struct Plan {
  Image left, right;
  bool enable = true;
  bool complete = true;  // sent whole (not broken or abandoned)
  std::size_t sent = 0;  // its pixels queued before the break (all when complete)
};

struct Expected {
  int plan = -1;
  bool rectified = false;
  Image left, right;  // the output the frame must produce
};

struct OutFrame {
  std::vector<std::uint8_t> left, right;
  std::vector<bool> line_start;
};

struct Options {
  double cam_gap = 0.0;     // probability of an idle clock before a beat
  double out_stall = 0.0;   // probability of out_ready_i low
  double map_rate = 0.3;    // probability of a map write per clock (when queued)
};

class Bench {
 public:
  explicit Bench(std::uint64_t seed)
      : rng_(seed), sim_(seed, [](Vstereo_rectifier& m) {
          m.enable_i = 0;
          m.abandon_i = 0;
          m.cam_valid_i = 0;
          m.out_ready_i = 1;
          m.map_wr_i = 0;
          m.map_swap_i = 0;
        }) {
    for (auto& b : known_) b.fill(false);
    for (int i = 0; i < 4; ++i) sim_.clock();
    EXPECT_EQ(sim_.io().map_active_o, 0);
    EXPECT_EQ(sim_.io().map_swap_pending_o, 0);
  }

  Options opt;

  // Queues a frame: `cut` breaks it (0 none, 1 frame start after `at` pixels (the next frame's),
  // 2 a line start `at` pixels into line `row`, 3 an extra pixel at the end of line `row`),
  // `abandon_at` raises abandon_i before that pixel.
  int frame(const Image& l, const Image& r, bool enable, int cut = 0, int row = 0, int at = 0,
            int abandon_at = -1) {
    const int id = static_cast<int>(plans_.size());
    plans_.push_back({l, r, enable, cut == 0 && abandon_at < 0});
    int n = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x, ++n) {
        plans_[id].sent = static_cast<std::size_t>(n);
        if (cut == 1 && n == at) return id;
        if (cut == 2 && y == row && x == at) {
          push_pixel(id, false, true, 0, 0, enable);  // early line start: breaks the frame
          ++breaks_;
          garbage(5);
          return id;
        }
        Beat b{n == 0, x == 0 && y > 0, l.at(x, y), r.at(x, y), enable, id, n == abandon_at};
        cam_.push_back(b);
        if (cut == 3 && y == row && x == kWidth - 1) {
          push_pixel(id, false, false, 1, 2, enable);  // pixel beyond Width
          ++breaks_;
          garbage(5);
          return id;
        }
      }
    plans_[id].sent = static_cast<std::size_t>(n);
    return id;
  }
  void frame_cut_by_next(const Image& l, const Image& r, bool enable, int at) {
    frame(l, r, enable, 1, 0, at);
    if (enable) ++breaks_;  // a pass-through frame is not the rectifier's to check
  }
  // Valid pixels without a frame start (random line starts): ignored between frames.
  void garbage(int n) {
    for (int i = 0; i < n; ++i) {
      Beat b{false, (rng_() & 3) == 0, static_cast<std::uint8_t>(rng_()),
             static_cast<std::uint8_t>(rng_()), (rng_() & 1) != 0, -1, false};
      cam_.push_back(b);
    }
  }
  // Queues a map: every node byte in random order (with writes outside the grid mixed in),
  // then a swap request.
  void load_map(const hls::StereoRectifyMap& m, bool swap = true) {
    auto bytes = map_bytes(m);
    std::uniform_int_distribution<int> col(kCols, 31), row(kRows, kMapBytes / 256 - 1);
    for (int i = 0; i < 20; ++i) {  // out of the grid: not stored, must not alias
      const int gx = (i % 2 == 0) ? col(rng_) : static_cast<int>(rng_() % 32);
      const int gy = (i % 2 == 0) ? static_cast<int>(rng_() % 32) : row(rng_);
      if (gx < kCols && gy < kRows) continue;
      bytes.emplace_back(hls::rect_map_address(gx, gy) + static_cast<int>(rng_() % 8),
                         static_cast<std::uint8_t>(rng_()));
    }
    std::shuffle(bytes.begin(), bytes.end(), rng_);
    for (const auto& [a, d] : bytes) map_.push_back({a, d, false});
    if (swap) map_.push_back({0, 0, true});
  }
  bool map_queued() const { return !map_.empty(); }

  // Clocks until everything queued is sent and the output has been quiet for a while.
  void run(int max_cycles = 2'000'000) {
    int quiet = 0;
    for (int c = 0; c < max_cycles; ++c) {
      const bool busy = step();
      quiet = busy ? 0 : quiet + 1;
      if (cam_.empty() && map_.empty() && quiet > 64) return;
    }
    ADD_FAILURE() << "the bench did not finish within " << max_cycles << " cycles";
  }
  // Clocks until the map queue is empty (the camera idles meanwhile unless beats are queued).
  void run_map() {
    while (!map_.empty()) step();
  }

  // Checks every output frame against its expectation; returns the number of bad frames.
  int check(const char* what) {
    int bad = 0;
    std::size_t o = 0;
    for (std::size_t e = 0; e < expected_.size(); ++e) {
      const Expected& ex = expected_[e];
      const Plan& plan = plans_[ex.plan];
      if (o >= out_.size()) {
        ADD_FAILURE() << what << ": frame " << e << " (plan " << ex.plan << ") has no output";
        ++bad;
        continue;
      }
      const OutFrame& f = out_[o++];
      const std::size_t n = static_cast<std::size_t>(kWidth) * kHeight;
      std::string problem;
      if (plan.complete && f.left.size() != n && !(!ex.rectified && f.left.size() > n))
        problem = "size " + std::to_string(f.left.size()) + ", want " + std::to_string(n);
      if (ex.rectified && f.left.size() > n) problem = "size " + std::to_string(f.left.size());
      // A pass-through frame passes whatever follows its pixels (a cut one: the garbage that
      // follows them) until the next frame start.
      const std::size_t checked = std::min(ex.rectified ? n : plan.sent, f.left.size());
      if (ex.rectified && f.left.size() > plan.sent)
        problem = "size " + std::to_string(f.left.size()) + " beyond the pixels sent";
      for (std::size_t i = 0; i < checked && problem.empty(); ++i) {
        const int x = static_cast<int>(i % kWidth), y = static_cast<int>(i / kWidth);
        if (f.left[i] != ex.left.at(x, y) || f.right[i] != ex.right.at(x, y))
          problem = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") rtl " +
                    std::to_string(f.left[i]) + "/" + std::to_string(f.right[i]) + " model " +
                    std::to_string(ex.left.at(x, y)) + "/" + std::to_string(ex.right.at(x, y));
        else if (i > 0 && f.line_start[i] != (x == 0))
          problem = "line start at pixel " + std::to_string(i);
      }
      if (!problem.empty()) {
        ++bad;
        ADD_FAILURE() << what << ": frame " << e << " (plan " << ex.plan
                      << (ex.rectified ? ", rectified" : ", pass-through") << ", "
                      << (plan.complete ? "complete" : "cut") << "): " << problem;
      }
    }
    EXPECT_EQ(o, out_.size()) << what << ": output frames without a frame start taken";
    EXPECT_EQ(sync_lost_, breaks_) << what << ": sync_lost_o pulses";
    return bad;
  }
  std::size_t frames_out() const { return out_.size(); }
  std::size_t rectified_frames() const {
    return static_cast<std::size_t>(std::count_if(expected_.begin(), expected_.end(),
                                                  [](const Expected& e) { return e.rectified; }));
  }
  std::uint64_t cycles() const { return cycles_; }
  // Clocks from the first output pixel of the last rectified frame to its last one.
  std::uint64_t last_frame_span() const { return last_span_; }
  // Clocks from the last frame start taken to its first output pixel's transfer.
  std::uint64_t first_out_latency() const { return first_out_latency_; }
  // Clocks from the camera pixel taken before the last frame start to that frame start.
  std::uint64_t last_fs_wait() const { return fs_wait_; }
  Vstereo_rectifier& io() { return sim_.io(); }

 private:
  struct MapWrite {
    int addr;
    std::uint8_t data;
    bool swap;
  };

  void push_pixel(int id, bool fs, bool ls, std::uint8_t l, std::uint8_t r, bool enable) {
    cam_.push_back({fs, ls, l, r, enable, id, false});
  }

  hls::RectifyGrid grid_of(int buffer, int coord_offset, bool& known) const {
    hls::RectifyGrid g = hls::RectifyGrid::identity(kWidth, kHeight);
    for (int gy = 0; gy < kRows; ++gy)
      for (int gx = 0; gx < kCols; ++gx) {
        const int a = hls::rect_map_address(gx, gy) + coord_offset;
        known = known && known_[buffer][a] && known_[buffer][a + 1] && known_[buffer][a + 2] &&
                known_[buffer][a + 3];
        g.source_x[gy * kCols + gx] = static_cast<std::int16_t>(
            bytes_[buffer][a] | (bytes_[buffer][a + 1] << 8));
        g.source_y[gy * kCols + gx] = static_cast<std::int16_t>(
            bytes_[buffer][a + 2] | (bytes_[buffer][a + 3] << 8));
      }
    return g;
  }

  // One clock: drive, evaluate, observe, edge, update the model. Returns whether anything
  // moved (a camera or output transfer, or output valid).
  bool step() {
    auto& m = sim_.io();
    // Camera.
    bool present = false;
    if (!cam_.empty()) {
      if (!in_gap_ && opt.cam_gap > 0 && std::bernoulli_distribution(opt.cam_gap)(rng_))
        in_gap_ = true;
      else if (in_gap_ && !std::bernoulli_distribution(opt.cam_gap)(rng_))
        in_gap_ = false;
      present = !in_gap_;
    }
    Beat* b = present ? &cam_.front() : nullptr;
    m.abandon_i = 0;
    if (b) {
      m.cam_valid_i = 1;
      m.cam_frame_start_i = b->fs;
      m.cam_line_start_i = b->ls;
      m.cam_left_i = b->left;
      m.cam_right_i = b->right;
      m.enable_i = b->enable;
      if (b->abandon) {
        m.abandon_i = 1;
        b->abandon = false;
      }
    } else {
      m.cam_valid_i = 0;
      m.cam_frame_start_i = rng_() & 1;
      m.cam_line_start_i = rng_() & 1;
      m.cam_left_i = rng_() & 0xff;
      m.cam_right_i = rng_() & 0xff;
      m.enable_i = rng_() & 1;
    }
    // Output.
    m.out_ready_i = !(opt.out_stall > 0 && std::bernoulli_distribution(opt.out_stall)(rng_));
    // Map port.
    m.map_wr_i = 0;
    m.map_swap_i = 0;
    m.map_addr_i = rng_() & (kMapBytes - 1);
    m.map_wdata_i = rng_() & 0xff;
    std::optional<MapWrite> w;
    if (!map_.empty() && std::bernoulli_distribution(opt.map_rate)(rng_)) {
      w = map_.front();
      map_.pop_front();
      if (w->swap) {
        m.map_swap_i = 1;
      } else {
        m.map_wr_i = 1;
        m.map_addr_i = static_cast<std::uint16_t>(w->addr);
        m.map_wdata_i = w->data;
      }
    }
    m.eval();
    // Pass-through: the camera port is wired to the output (except for the frame start of a
    // rectified frame, which the rectifier takes).
    if (pass_mode_ && !(m.cam_valid_i && m.cam_frame_start_i && m.enable_i)) {
      const bool same = m.out_valid_o == m.cam_valid_i && m.cam_ready_o == m.out_ready_i &&
                        (!m.cam_valid_i || (m.out_frame_start_o == m.cam_frame_start_i &&
                                            m.out_line_start_o == m.cam_line_start_i &&
                                            m.out_left_o == m.cam_left_i &&
                                            m.out_right_o == m.cam_right_i));
      if (!same && ++pass_errors_ <= 3)
        ADD_FAILURE() << "cycle " << cycles_ << ": pass-through port differs from the camera";
    }
    const bool cam_take = m.cam_valid_i && m.cam_ready_o;
    const bool fs_take = cam_take && m.cam_frame_start_i;
    const bool out_take = m.out_valid_o && m.out_ready_i;
    const bool out_fs = m.out_frame_start_o, out_ls = m.out_line_start_o;
    const std::uint8_t out_l = m.out_left_o, out_r = m.out_right_o;
    const bool moved = cam_take || out_take || m.out_valid_o;
    sim_.clock();
    ++cycles_;
    if (m.sync_lost_o) ++sync_lost_;

    // Model: map write into the back buffer, then the swap at a frame start.
    if (w && !w->swap) {
      bytes_[1 - active_][w->addr] = w->data;
      known_[1 - active_][w->addr] = true;
    }
    if (fs_take) {
      // The previous rectified frame, if sent whole, has left completely.
      const std::size_t n = static_cast<std::size_t>(kWidth) * kHeight;
      if (!expected_.empty() && expected_.back().rectified &&
          plans_[expected_.back().plan].complete) {
        EXPECT_TRUE(out_.size() == expected_.size() && out_.back().left.size() == n)
            << "cycle " << cycles_ << ": a frame start taken before the previous frame's output";
      }
      pass_mode_ = !b->enable;
      fs_wait_ = cycles_ - last_take_cycle_;
      fs_cycle_ = cycles_;
      if (pending_) active_ = 1 - active_;
      pending_ = false;
      Expected ex;
      ex.plan = b->frame;
      ex.rectified = b->enable;
      const Plan& p = plans_[b->frame];
      if (ex.rectified) {
        bool known = true;
        const hls::RectifyGrid gl = grid_of(active_, 0, known), gr = grid_of(active_, 4, known);
        EXPECT_TRUE(known) << "testbench: a rectified frame reads map bytes never written";
        ex.left = hls::rectify(p.left, gl, kBand);
        ex.right = hls::rectify(p.right, gr, kBand);
      } else {
        ex.left = p.left;
        ex.right = p.right;
      }
      expected_.push_back(std::move(ex));
    }
    if (w && w->swap) pending_ = true;
    EXPECT_EQ(m.map_active_o, active_) << "cycle " << cycles_;
    EXPECT_EQ(m.map_swap_pending_o, pending_) << "cycle " << cycles_;

    // Output frames.
    if (out_take) {
      if (out_fs) {
        out_.emplace_back();
        first_out_cycle_ = cycles_;
        first_out_latency_ = cycles_ - fs_cycle_;
      }
      if (!out_.empty()) {
        out_.back().left.push_back(out_l);
        out_.back().right.push_back(out_r);
        out_.back().line_start.push_back(out_ls);
        if (out_.back().left.size() == static_cast<std::size_t>(kWidth) * kHeight)
          last_span_ = cycles_ - first_out_cycle_ + 1;
      }
    }
    if (cam_take) {
      cam_.pop_front();
      last_take_cycle_ = cycles_;
    }
    return moved;
  }

  std::mt19937_64 rng_;
  Sim<Vstereo_rectifier> sim_;
  std::deque<Beat> cam_;
  std::deque<MapWrite> map_;
  bool in_gap_ = false;
  std::vector<Plan> plans_;
  std::vector<Expected> expected_;
  std::vector<OutFrame> out_;
  std::array<std::array<std::uint8_t, kMapBytes>, 2> bytes_{};
  std::array<std::array<bool, kMapBytes>, 2> known_{};
  int active_ = 0;
  bool pending_ = false;
  bool pass_mode_ = true;  // after reset, and after a pass-through frame start
  int pass_errors_ = 0;
  int sync_lost_ = 0, breaks_ = 0;
  std::uint64_t cycles_ = 0, first_out_cycle_ = 0, last_span_ = 0, fs_cycle_ = 0;
  std::uint64_t first_out_latency_ = 0, fs_wait_ = 0, last_take_cycle_ = 0;
};

// Loads `m` into the back buffer and makes it active with a pass-through frame start (the
// map RAM is undefined until written, so both buffers are loaded before rectified frames).
void install(Bench& bench, const hls::StereoRectifyMap& m, std::mt19937_64& rng) {
  bench.load_map(m);
  bench.run_map();
  bench.frame(noise_image(rng), noise_image(rng), false);
  bench.run();
}

hls::StereoRectifyMap identity_map() { return hls::StereoRectifyMap::identity(kWidth, kHeight); }

TEST(RtlRectifier, IdentityPassesImagesThrough) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(81);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, identity_map(), rng);
  for (int k = 0; k < 3; ++k) {
    bench.opt.cam_gap = 0.1 * k;
    bench.opt.out_stall = 0.15 * k;
    const Image l = noise_image(rng), r = noise_image(rng);
    bench.frame(l, r, true);
    bench.run();
  }
  EXPECT_EQ(bench.check("identity"), 0);
  EXPECT_EQ(bench.rectified_frames(), 3u);
}

TEST(RtlRectifier, SmoothShiftedAndGarbageMapsWithStalls) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(82);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  std::vector<hls::StereoRectifyMap> maps;
  maps.push_back({shifted(3, 1), shifted(-2, -1)});
  maps.push_back({shifted(0, kReach), shifted(0, -kReach)});
  maps.push_back({smooth_grid(rng, 4.0, kReach * 0.8), smooth_grid(rng, 6.0, kReach * 0.5)});
  maps.push_back({smooth_grid(rng, 20.0, kReach * 1.5), smooth_grid(rng, 2.0, kReach * 3.0)});
  maps.push_back({garbage_grid(rng), garbage_grid(rng)});
  maps.push_back({shifted(-kWidth, kHeight), shifted(kWidth + 5, -kHeight - 3)});
  install(bench, maps[0], rng);
  for (std::size_t k = 0; k < maps.size(); ++k) {
    bench.opt.cam_gap = (k % 3) * 0.2;
    bench.opt.out_stall = ((k + 1) % 3) * 0.25;
    // The next map goes into the back buffer while this frame runs; the swap waits for the
    // next frame start.
    if (k + 1 < maps.size()) bench.load_map(maps[k + 1]);
    bench.frame(textured_image(rng), noise_image(rng), true);
    bench.run();
    bench.run_map();
  }
  EXPECT_EQ(bench.check("maps"), 0);
  EXPECT_EQ(bench.rectified_frames(), maps.size());
}

TEST(RtlRectifier, BackToBackFramesWithPassThroughBetween) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(83);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, {smooth_grid(rng, 3.0, 2.0), smooth_grid(rng, 3.0, 2.0)}, rng);
  bench.opt.cam_gap = 0.05;
  bench.opt.out_stall = 0.1;
  bench.opt.map_rate = 0.05;  // slow writes: swaps land on various frames, mid-frame writes
  // Frames queued back to back (no blanking, garbage between some), maps loaded meanwhile.
  bench.load_map({smooth_grid(rng, 5.0, 3.0), garbage_grid(rng)});
  bench.load_map({shifted(1, 0), shifted(0, 1)});
  for (int k = 0; k < 8; ++k) {
    const bool enable = k % 3 != 2;
    bench.frame(textured_image(rng), textured_image(rng), enable);
    if (k % 2 == 1) bench.garbage(7);
  }
  bench.run();
  EXPECT_EQ(bench.check("back to back"), 0);
  EXPECT_EQ(bench.frames_out(), 1u + 8u);  // with install()'s
}

TEST(RtlRectifier, BrokenGeometryThenGoodFrames) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(84);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, {smooth_grid(rng, 3.0, 2.0), shifted(2, -1)}, rng);
  bench.load_map({shifted(-1, 1), smooth_grid(rng, 4.0, 3.0)});
  bench.opt.cam_gap = 0.1;
  bench.opt.out_stall = 0.2;
  const int late = kReach + 4;  // rows in: the output frame has begun
  // A frame start after `late` rows and a few pixels: the next frame begins at once.
  bench.frame_cut_by_next(noise_image(rng), noise_image(rng), true, late * kWidth + 5);
  bench.frame(textured_image(rng), noise_image(rng), true);
  // A line start 10 pixels into a line, then the rest of the frame as garbage.
  bench.frame(noise_image(rng), noise_image(rng), true, 2, late, 10);
  bench.garbage(30);
  bench.frame(textured_image(rng), noise_image(rng), true);
  // A pixel beyond Width on a later line.
  bench.frame(noise_image(rng), noise_image(rng), true, 3, late + 2);
  bench.frame(noise_image(rng), textured_image(rng), true);
  // A pass-through frame cut by a rectified one (not the rectifier's error), then good frames.
  bench.frame_cut_by_next(noise_image(rng), noise_image(rng), false, 3 * kWidth);
  bench.frame(textured_image(rng), noise_image(rng), true);
  bench.run();
  EXPECT_EQ(bench.check("broken"), 0);
  EXPECT_EQ(bench.frames_out(), 1u + 8u);  // with install()'s
}

TEST(RtlRectifier, AbandonDropsTheFrame) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(85);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, {shifted(1, 1), smooth_grid(rng, 3.0, 2.0)}, rng);
  bench.opt.out_stall = 0.3;
  bench.opt.cam_gap = 0.05;
  // Abandoned mid-frame: the remaining pixels are ignored, the next frame is whole.
  bench.frame(noise_image(rng), noise_image(rng), true, 0, 0, 0, (kReach + 4) * kWidth + 3);
  bench.frame(textured_image(rng), noise_image(rng), true);
  // Abandoned in the last row (input done soon after, output still running).
  bench.frame(noise_image(rng), noise_image(rng), true, 0, 0, 0,
              kWidth * kHeight - kWidth / 2);
  bench.frame(noise_image(rng), textured_image(rng), true);
  // Abandon during a pass-through frame does nothing to it.
  bench.frame(noise_image(rng), noise_image(rng), false, 0, 0, 0, 5 * kWidth);
  bench.frame(textured_image(rng), noise_image(rng), true);
  bench.run();
  // The pass-through frame was "abandoned" by the plan but passes whole.
  EXPECT_EQ(bench.check("abandon"), 0);
  EXPECT_EQ(bench.frames_out(), 1u + 6u);  // with install()'s
}

// With the camera never pausing and the output never stalled, a rectified frame's output
// leaves one pixel per clock (the camera is held by the band only as much as it must be).
TEST(RtlRectifier, OnePixelPerClock) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(86);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, identity_map(), rng);
  bench.frame(noise_image(rng), noise_image(rng), true);
  bench.frame(noise_image(rng), noise_image(rng), true);
  bench.run();
  EXPECT_EQ(bench.check("throughput"), 0);
  EXPECT_EQ(bench.last_frame_span(), static_cast<std::uint64_t>(kWidth) * kHeight);
  // The first output pixel waits in stage 3 (the front runs ahead) for rows 0 .. Reach: it is
  // valid 3 edges after the edge that writes row Reach's last pixel, and leaves at the next.
  std::cout << "first output pixel " << bench.first_out_latency()
            << " clocks after the frame start (rows 0.." << kReach << " take "
            << (kReach + 1) * kWidth << ")\n";
  EXPECT_EQ(bench.first_out_latency(), static_cast<std::uint64_t>((kReach + 1) * kWidth + 3));
  // The second frame's start waits for the first frame's output: Reach + 1 rows after its last
  // pixel in, and the pipeline (the sensor's vertical blanking, if it cannot wait).
  std::cout << "next frame start taken " << bench.last_fs_wait()
            << " clocks after the last pixel of the frame before\n";
  EXPECT_EQ(bench.last_fs_wait(), static_cast<std::uint64_t>((kReach + 1) * kWidth + 4));
}

// The camera runs ahead of a slow output: it is held by the band (cam_ready_o), and rows it
// writes never overwrite rows still to be sampled (maps reaching the band's edges exactly).
TEST(RtlRectifier, CameraAheadOfSlowOutput) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(87);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, {shifted(0, -kReach), shifted(1, kReach)}, rng);
  bench.opt.out_stall = 0.6;
  bench.load_map({smooth_grid(rng, 2.0, kReach + 1.0), shifted(-1, -kReach - 1)});
  for (int k = 0; k < 3; ++k) bench.frame(noise_image(rng), noise_image(rng), true);
  bench.run();
  bench.opt.out_stall = 0.9;
  bench.frame(noise_image(rng), noise_image(rng), true);
  bench.run();
  EXPECT_EQ(bench.check("camera ahead"), 0);
  EXPECT_EQ(bench.rectified_frames(), 4u);
}

// Many random frames: maps of every kind loaded while frames run, pass-through and rectified
// frames, breaks, abandons, garbage, gaps and stalls, all mixed.
TEST(RtlRectifier, RandomMix) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(88);
  std::mt19937_64 rng(seed);
  Bench bench(seed);
  install(bench, {smooth_grid(rng, 3.0, 2.0), garbage_grid(rng)}, rng);
  install(bench, {shifted(2, 1), smooth_grid(rng, 5.0, 4.0)}, rng);
  auto random_grid = [&]() {
    switch (rng() % 4) {
      case 0: return smooth_grid(rng, 8.0, kReach * 1.2);
      case 1: return shifted(static_cast<int>(rng() % 11) - 5, static_cast<int>(rng() % 9) - 4);
      case 2: return garbage_grid(rng);
      default: return hls::RectifyGrid::identity(kWidth, kHeight);
    }
  };
  std::uniform_int_distribution<int> row(kReach + 3, kHeight - 1), col(1, kWidth - 1);
  for (int k = 0; k < 40; ++k) {
    bench.opt.cam_gap = 0.1 * static_cast<double>(rng() % 4);
    bench.opt.out_stall = 0.15 * static_cast<double>(rng() % 5);
    bench.opt.map_rate = 0.02 + 0.1 * static_cast<double>(rng() % 4);
    if (!bench.map_queued() && rng() % 2 == 0) bench.load_map({random_grid(), random_grid()});
    const bool enable = rng() % 4 != 0;
    const Image l = rng() % 2 ? noise_image(rng) : textured_image(rng);
    const Image r = rng() % 2 ? noise_image(rng) : textured_image(rng);
    switch (rng() % 8) {
      case 0: bench.frame_cut_by_next(l, r, enable, row(rng) * kWidth + col(rng)); break;
      case 1: bench.frame(l, r, enable, 0, 0, 0, row(rng) * kWidth + col(rng)); break;
      case 2:
        if (enable) {
          // (A pixel beyond Width after the last line's end is garbage after a whole frame.)
          const int cut = 2 + static_cast<int>(rng() % 2);
          bench.frame(l, r, enable, cut, std::min(row(rng), kHeight - 1 - (cut == 3)), col(rng));
          break;
        }
        [[fallthrough]];
      default: bench.frame(l, r, enable);
    }
    if (rng() % 3 == 0) bench.garbage(static_cast<int>(rng() % 20));
    if (rng() % 4 == 0) bench.run();  // sometimes a pause between frames
  }
  bench.frame(textured_image(rng), noise_image(rng), true);
  bench.run();
  EXPECT_EQ(bench.check("random mix"), 0);
  std::cout << bench.rectified_frames() << " rectified frames of " << bench.frames_out()
            << " in " << bench.cycles() << " clocks\n";
}

}  // namespace
