// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/hls/stereo_model.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>


namespace stereowalk::hls {

EngineParams EngineParams::defaults() {
  EngineParams p{};
  for (const auto& f : kEngineParamFields) p.*f.member = static_cast<std::uint8_t>(f.info->reset);
  return p;
}

std::string describe(const EngineParams& params) {
  std::string out;
  for (const auto& f : kEngineParamFields) {
    std::string key(f.info->name);
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out += (out.empty() ? "" : ", ") + key + " " + std::to_string(params.*f.member);
  }
  return out;
}

std::optional<std::string> EngineParams::check(int image_width, int image_height,
                                               int window) const {
  namespace rm = regmap;
  auto out_of_range = [](const rm::FieldInfo& f, unsigned v) -> std::optional<std::string> {
    if (v < f.min || v > f.max)
      return std::string(f.name) + " = " + std::to_string(v) + " is outside its range " +
             std::to_string(f.min) + ".." + std::to_string(f.max);
    return std::nullopt;
  };
  for (const auto& f : kEngineParamFields)
    if (auto problem = out_of_range(*f.info, this->*f.member)) return problem;
  if (disp_max < disp_min + rm::kDispRangeMinGap)
    return "disparity range " + std::to_string(disp_min) + ".." + std::to_string(disp_max) +
           " is too small: DISP_MAX must be at least DISP_MIN + " +
           std::to_string(rm::kDispRangeMinGap);
  if (!is_supported_window(window))
    return "window " + std::to_string(window) + " is not supported (5, 7, 9 or 11)";
  const int q = window_reach(window);
  if (image_width < 2 * q + 1 || image_height < 2 * q + 1)
    return "image " + std::to_string(image_width) + "x" + std::to_string(image_height) +
           " is smaller than the " + std::to_string(2 * q + 1) + "x" + std::to_string(2 * q + 1) +
           " pixels a " + std::to_string(window) + "x" + std::to_string(window) +
           " window of 7x7 census codes reads";
  if (image_width < 2 * q + 3 + first_disparity())
    return "the first disparity DISP_OFFSET + DISP_MIN = " + std::to_string(first_disparity()) +
           " does not fit an image " + std::to_string(image_width) + " pixels wide with a " +
           std::to_string(window) + "-pixel window (needs width >= " + std::to_string(2 * q + 3) +
           " + DISP_OFFSET + DISP_MIN)";
  return std::nullopt;
}

namespace {

// The per-pixel stage; inlined into the row loop (it runs once per pixel of every frame).
[[gnu::always_inline]] inline PixelOut finish_pixel_inline(const CostSearch& s, int last_d,
                                                           int right_best_d,
                                                           const EngineParams& params) {
  PixelOut out;
  const int lo = params.first_disparity();
  if (last_d - lo < 2) {
    out.flags = kFlagBorder;
    return out;
  }
  if (last_d < params.last_disparity()) out.flags |= kFlagTruncated;
  const int b = s.best_d;
  const int rel_d = b - params.disp_offset;
  if (b == lo || b == last_d) {
    out.flags |= kFlagRangeEdge;
    out.disparity16 = static_cast<std::uint16_t>(rel_d << kSubpixelBits);
    return out;
  }
  out.disparity16 = static_cast<std::uint16_t>((rel_d << kSubpixelBits) +
                                               cost_subpixel_offset16(s.minus, s.best, s.plus));
  if (std::abs(b - right_best_d) > params.lr_max_diff) out.flags |= kFlagLrMismatch;
  if (is_ambiguous(s.best, s.second, params.uniqueness)) out.flags |= kFlagAmbiguous;
  out.reliability = margin_reliability(s.best, s.second);
  if ((out.flags & ~kFlagTruncated) == 0 && out.reliability >= params.reliability_min)
    out.flags |= kFlagValid;
  return out;
}

void check_inputs(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                  const EngineParams& params, int window) {
  if (left.width() != right.width() || left.height() != right.height())
    throw std::invalid_argument("left and right images differ in size (" +
                                std::to_string(left.width()) + "x" + std::to_string(left.height()) +
                                " vs " + std::to_string(right.width()) + "x" +
                                std::to_string(right.height()) + ")");
  if (auto problem = params.check(left.width(), left.height(), window))
    throw std::invalid_argument(*problem);
}

DisparityFrame make_frame(int width, int height, const EngineParams& params) {
  return {Plane<std::uint16_t>(width, height), Plane<std::uint8_t>(width, height),
          Plane<std::uint8_t>(width, height, kFlagBorder), params.disp_offset};
}

void store(DisparityFrame& frame, int x, int y, const PixelOut& p) {
  frame.disparity16.at(x, y) = p.disparity16;
  frame.reliability.at(x, y) = p.reliability;
  frame.flags.at(x, y) = p.flags;
}

// The census codes of image row y (census_code); 0 where the 7x7 window leaves the image. Eight
// neighbours at a time make one byte of every code along the whole row, so the comparisons run
// on bytes and vectorize 64 wide.
void census_row(const Plane<std::uint8_t>& image, int y, CensusCode* __restrict code) {
  constexpr int r = kCensusRadius;
  const int width = image.width();
  std::fill(code, code + width, CensusCode{0});
  if (y < r || y >= image.height() - r) return;
  const int x_end = width - r;
  const std::uint8_t* __restrict centre = image.row(y);
  std::array<const std::uint8_t*, kCensusBits> neighbour{};
  int k = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx != 0 || dy != 0) neighbour[static_cast<std::size_t>(k++)] = image.row(y + dy) + dx;
  std::vector<std::uint8_t> byte(static_cast<std::size_t>(width));
  std::uint8_t* __restrict b = byte.data();
  for (int group = 0; group < kCensusBits / 8; ++group) {
    std::fill(b, b + width, std::uint8_t{0});
    for (int j = 0; j < 8; ++j) {
      const std::uint8_t* __restrict n = neighbour[static_cast<std::size_t>(8 * group + j)];
      for (int x = r; x < x_end; ++x) b[x] = static_cast<std::uint8_t>(b[x] | (n[x] > centre[x]) << j);
    }
    for (int x = r; x < x_end; ++x) code[x] |= CensusCode{b[x]} << (8 * group);
  }
}

template <typename Work>
void parallel_rows(int rows, int threads, Work work) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::clamp(threads, 1, std::max(1, rows / 8));
  std::vector<std::jthread> pool;
  for (int i = 1; i < threads; ++i)
    pool.emplace_back(work, rows * i / threads, rows * (i + 1) / threads);
  work(0, rows / threads);
}

// Computes the output rows [row_begin, row_end) of a frame. The structure is the hardware's:
// per disparity unit a column sum of Hamming costs over the window's rows, updated recursively as
// the window moves down one row (the entering row's costs added, the leaving row's, kept in a
// ring of Win rows of costs, subtracted), a box sum along the row, then the minima. Every array is
// [unit][column], so each stage is a loop along the row that vectorizes; the minima carry
// (cost << 6 | unit), whose minimum is the smallest cost at the smallest unit.
template <int Win>
class RowBand {
 public:
  static constexpr int kA = Win / 2;
  static constexpr int kQ = kCensusRadius + kA;
  static constexpr int kUnitBits = 6;
  static_assert(kMaxDisparities == 1 << kUnitBits);

  RowBand(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
          const EngineParams& params)
      : left_(left), right_(right), params_(params), width_(left.width()),
        lo_(params.first_disparity()), hi_(params.last_disparity()), units_(hi_ - lo_ + 1) {
    const auto cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(units_);
    col_.assign(cells, 0);
    cost_.assign(cells, 0);
    for (auto* ring : {&census_l_, &census_r_})
      ring->assign(static_cast<std::size_t>(width_) * kRingRows, 0);
    entering_.assign(cells, 0);
    hamming_ring_.assign(cells * Win, 0);
    three_.assign(static_cast<std::size_t>(width_), 0);
    for (auto* v : {&best_, &second_, &right_best_}) v->assign(static_cast<std::size_t>(width_), 0);
  }

  void run(int row_begin, int row_end, DisparityFrame& out) {
    for (int y = row_begin; y < row_end; ++y) {
      if (y == row_begin) init_columns(y); else advance_columns(y);
      compute_row(y, out);
    }
  }

 private:
  static constexpr int kRingRows = Win + 1;

  // Census row yy of both cameras into its ring slot (the ring holds rows yy - Win .. yy).
  void census_into_ring(int yy) {
    const std::size_t slot = static_cast<std::size_t>(yy % kRingRows) * static_cast<std::size_t>(width_);
    census_row(left_, yy, census_l_.data() + slot);
    census_row(right_, yy, census_r_.data() + slot);
  }
  const CensusCode* ring_row(const std::vector<CensusCode>& ring, int yy) const {
    return ring.data() + static_cast<std::size_t>(yy % kRingRows) * static_cast<std::size_t>(width_);
  }

  std::size_t at(int unit, int x) const {
    return static_cast<std::size_t>(unit) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }

  // Hamming costs of census row yy per unit and column (0 where x - d is left of the image;
  // the columns whose right code lies in the census border are never summed into a cost).
  void hamming_row(int yy, std::uint8_t* h) const {
    const CensusCode* __restrict l = ring_row(census_l_, yy);
    const CensusCode* __restrict r = ring_row(census_r_, yy);
    const int width = width_, lo = lo_;
    for (int u = 0; u < units_; ++u) {
      const int d = std::min(lo + u, width);
      std::uint8_t* __restrict hu = h + at(u, 0);
      std::fill(hu, hu + d, std::uint8_t{0});
      for (int x = d; x < width; ++x) hu[x] = static_cast<std::uint8_t>(hamming(l[x], r[x - d]));
    }
  }

  std::uint8_t* hamming_slot(int yy) {
    return hamming_ring_.data() + static_cast<std::size_t>(yy % Win) * col_.size();
  }

  void init_columns(int y) {
    std::fill(col_.begin(), col_.end(), std::uint16_t{0});
    for (int j = y - kA; j <= y + kA; ++j) {
      census_into_ring(j);
      std::uint8_t* h = hamming_slot(j);
      hamming_row(j, h);
      for (std::size_t i = 0; i < col_.size(); ++i) col_[i] = static_cast<std::uint16_t>(col_[i] + h[i]);
    }
  }

  // The window moves down one row: census row y + a enters, y - a - 1 leaves; the leaving row's
  // costs are in the ring of Win rows of costs, in the slot the entering row takes.
  void advance_columns(int y) {
    census_into_ring(y + kA);
    std::uint8_t* __restrict in = entering_.data();
    std::uint8_t* __restrict ring = hamming_slot(y + kA);
    hamming_row(y + kA, in);
    std::uint16_t* __restrict c = col_.data();
    for (std::size_t i = 0; i < col_.size(); ++i) {
      c[i] = static_cast<std::uint16_t>(c[i] + in[i] - ring[i]);
      ring[i] = in[i];
    }
  }

  void compute_row(int y, DisparityFrame& out) {
    const int x_end = width_ - kQ;
    // Unit u is searched at x >= q + lo + u (the right window inside the image).
    auto first_x = [&](int u) { return std::min(kQ + lo_ + u, x_end); };
    for (int u = 0; u < units_; ++u) {
      const std::uint16_t* __restrict col = col_.data() + at(u, 0);
      std::uint16_t* __restrict cost = cost_.data() + at(u, 0);
      const int x_first = first_x(u);
      if constexpr (Win % 3 == 0) {
        // Sums of three columns, then of Win / 3 of those: half the additions.
        std::uint16_t* __restrict three = three_.data();
        for (int x = x_first - kA + 1; x < x_end + kA - 1; ++x)
          three[x] = static_cast<std::uint16_t>(col[x - 1] + col[x] + col[x + 1]);
        for (int x = x_first; x < x_end; ++x) {
          std::uint32_t sum = 0;
          for (int i = -kA + 1; i <= kA - 1; i += 3) sum += three[x + i];
          cost[x] = static_cast<std::uint16_t>(sum);
        }
      } else {
        for (int x = x_first; x < x_end; ++x) {
          std::uint32_t sum = 0;
          for (int i = -kA; i <= kA; ++i) sum += col[x + i];
          cost[x] = static_cast<std::uint16_t>(sum);
        }
      }
    }
    std::uint32_t* __restrict best = best_.data();
    std::uint32_t* __restrict second = second_.data();
    std::uint32_t* __restrict right_best = right_best_.data();
    std::fill(best_.begin(), best_.end(), ~0u);
    std::fill(second_.begin(), second_.end(), kCostNone);
    std::fill(right_best_.begin(), right_best_.end(), ~0u);
    const int lo = lo_;  // locals: the stores below must not make the compiler reload members
    for (int u = 0; u < units_; ++u) {
      const std::uint16_t* __restrict cost = cost_.data() + at(u, 0);
      const std::uint32_t unit = static_cast<std::uint32_t>(u);
      const int x_first = first_x(u);
      for (int x = x_first; x < x_end; ++x)
        best[x] = std::min(best[x], std::uint32_t{cost[x]} << kUnitBits | unit);
      // The right view: right pixel xr meets unit u at left pixel xr + lo + u.
      const std::uint16_t* __restrict diagonal = cost + lo + u;
      const int xr_end = x_end - lo - u;
      for (int xr = kQ; xr < xr_end; ++xr)
        right_best[xr] = std::min(right_best[xr], std::uint32_t{diagonal[xr]} << kUnitBits | unit);
    }
    for (int u = 0; u < units_; ++u) {
      const std::uint16_t* __restrict cost = cost_.data() + at(u, 0);
      const int x_first = first_x(u);
      for (int x = x_first; x < x_end; ++x) {
        const int bu = static_cast<int>(best[x] & (kMaxDisparities - 1));
        const bool far = u < bu - 1 || u > bu + 1;
        second[x] = far ? std::min<std::uint32_t>(second[x], cost[x]) : second[x];
      }
    }
    for (int x = kQ; x < x_end; ++x) {
      const int last_d = std::min(hi_, x - kQ);
      const int n = last_d - lo_ + 1;
      CostSearch s;
      int right_d = 0;
      if (n >= 3) {
        const int bu = static_cast<int>(best[x] & (kMaxDisparities - 1));
        s.best = best[x] >> kUnitBits;
        s.best_d = lo_ + bu;
        s.minus = bu > 0 ? cost_[at(bu - 1, x)] : kCostNone;
        s.plus = bu + 1 < n ? cost_[at(bu + 1, x)] : kCostNone;
        s.second = second[x];
        right_d = lo_ + static_cast<int>(right_best[x - s.best_d] & (kMaxDisparities - 1));
      }
      store(out, x, y, finish_pixel_inline(s, last_d, right_d, params_));
    }
  }

  const Plane<std::uint8_t>& left_;
  const Plane<std::uint8_t>& right_;
  const EngineParams params_;
  const int width_;
  const int lo_, hi_, units_;
  std::vector<std::uint16_t> col_, cost_;
  std::vector<CensusCode> census_l_, census_r_;  // rings of kRingRows rows
  std::vector<std::uint8_t> entering_, hamming_ring_;  // the ring: the last Win rows of costs
  std::vector<std::uint16_t> three_;  // the box's first step, one unit at a time
  std::vector<std::uint32_t> best_, second_, right_best_;
};

template <int Win>
void compute_bands(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                   const EngineParams& params, int threads, DisparityFrame& out) {
  constexpr int q = RowBand<Win>::kQ;
  const int first = q;
  const int rows = left.height() - 2 * q;
  parallel_rows(rows, threads, [&](int begin, int end) {
    RowBand<Win> worker(left, right, params);
    worker.run(first + begin, first + end, out);
  });
}

}  // namespace

PixelOut finish_pixel(const CostSearch& search, int last_d, int right_best_d,
                      const EngineParams& params) {
  return finish_pixel_inline(search, last_d, right_best_d, params);
}

Plane<CensusCode> census_transform(const Plane<std::uint8_t>& image) {
  Plane<CensusCode> out(image.width(), image.height(), 0);
  for (int y = 0; y < image.height(); ++y) census_row(image, y, out.row(y));
  return out;
}

DisparityFrame compute_disparity(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                                 const EngineParams& params, int window, int threads) {
  check_inputs(left, right, params, window);
  DisparityFrame out = make_frame(left.width(), left.height(), params);
  switch (window) {
    case 5: compute_bands<5>(left, right, params, threads, out); break;
    case 7: compute_bands<7>(left, right, params, threads, out); break;
    case 9: compute_bands<9>(left, right, params, threads, out); break;
    case 11: compute_bands<11>(left, right, params, threads, out); break;
    default: break;  // rejected by check_inputs
  }
  return out;
}

DisparityFrame compute_disparity_direct(const Plane<std::uint8_t>& left,
                                        const Plane<std::uint8_t>& right,
                                        const EngineParams& params, int window) {
  check_inputs(left, right, params, window);
  DisparityFrame out = make_frame(left.width(), left.height(), params);
  const int a = window / 2;
  const int q = window_reach(window);
  const int w = left.width();
  const int lo = params.first_disparity(), hi = params.last_disparity();
  auto code = [](const Plane<std::uint8_t>& img, int x, int y) {
    return census_code([&](int dx, int dy) { return img.at(x + dx, y + dy); });
  };
  // cost(x, d) of one row, summed directly; kCostNone where not searched.
  std::vector<std::uint32_t> cost(static_cast<std::size_t>(w) * (hi + 1), kCostNone);
  auto at = [&](int x, int d) -> std::uint32_t& { return cost[static_cast<std::size_t>(x) * (hi + 1) + d]; };
  for (int y = q; y < left.height() - q; ++y) {
    std::fill(cost.begin(), cost.end(), kCostNone);
    for (int x = q; x < w - q; ++x)
      for (int d = lo; d <= std::min(hi, x - q); ++d) {
        std::uint32_t c = 0;
        for (int j = -a; j <= a; ++j)
          for (int i = -a; i <= a; ++i)
            c += hamming(code(left, x + i, y + j), code(right, x + i - d, y + j));
        at(x, d) = c;
      }
    for (int x = q; x < w - q; ++x) {
      const int last_d = std::min(hi, x - q);
      CostSearch s;
      for (int d = lo; d <= last_d; ++d)
        if (at(x, d) < s.best || d == lo) { s.best = at(x, d); s.best_d = d; }
      for (int d = lo; d <= last_d; ++d)
        if (std::abs(d - s.best_d) >= 2) s.second = std::min(s.second, at(x, d));
      s.minus = s.best_d > lo ? at(x, s.best_d - 1) : kCostNone;
      s.plus = s.best_d < last_d ? at(x, s.best_d + 1) : kCostNone;
      // The right view's best at xr = x - b: the smallest d of the smallest cost(xr + d, d).
      const int xr = x - s.best_d;
      int right_d = s.best_d;
      if (last_d - lo >= 2) {
        std::uint32_t best = kCostNone + 1;
        for (int d = lo; d <= hi && xr + d < w - q; ++d)
          if (at(xr + d, d) < best) { best = at(xr + d, d); right_d = d; }
      }
      store(out, x, y, finish_pixel(s, last_d, right_d, params));
    }
  }
  return out;
}

Plane<float> disparity_to_float(const DisparityFrame& frame, int min_reliability) {
  const int w = frame.disparity16.width();
  const int h = frame.disparity16.height();
  Plane<float> out(w, h, std::numeric_limits<float>::infinity());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t f = frame.flags.at(x, y);
      const bool keep = min_reliability < 0
                            ? (f & kFlagValid) != 0
                            : (f & (kFlagBorder | kFlagRangeEdge)) == 0 &&
                                  frame.reliability.at(x, y) >= min_reliability;
      if (keep)
        out.at(x, y) = static_cast<float>(frame.disp_offset) +
                       static_cast<float>(frame.disparity16.at(x, y)) / (1 << kSubpixelBits);
    }
  return out;
}

}  // namespace stereowalk::hls
