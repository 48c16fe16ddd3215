#include "stereowalk/hls/stereo_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::hls {

EngineParams EngineParams::defaults() {
  namespace rm = regmap;
  return EngineParams{
      static_cast<std::uint8_t>(rm::kDispMin.reset),
      static_cast<std::uint8_t>(rm::kDispMax.reset),
      static_cast<std::uint8_t>(rm::kTextureMin.reset),
      static_cast<std::uint8_t>(rm::kScoreMin.reset),
      static_cast<std::uint8_t>(rm::kAmbiguityMin.reset),
      static_cast<std::uint8_t>(rm::kReliabilityMin.reset),
  };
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
  for (const auto& [field, value] :
       {std::pair{&rm::kDispMin, disp_min}, std::pair{&rm::kDispMax, disp_max},
        std::pair{&rm::kTextureMin, texture_min}, std::pair{&rm::kScoreMin, score_min},
        std::pair{&rm::kAmbiguityMin, ambiguity_min},
        std::pair{&rm::kReliabilityMin, reliability_min}}) {
    if (auto problem = out_of_range(*field, value)) return problem;
  }
  if (disp_max < disp_min + rm::kDispRangeMinGap)
    return "disparity range " + std::to_string(disp_min) + ".." + std::to_string(disp_max) +
           " is too small: DISP_MAX must be at least DISP_MIN + " +
           std::to_string(rm::kDispRangeMinGap);
  if (!is_supported_window(window))
    return "window " + std::to_string(window) + " is not supported (5, 7, 9 or 11)";
  if (image_width < window || image_height < window)
    return "image " + std::to_string(image_width) + "x" + std::to_string(image_height) +
           " is smaller than the " + std::to_string(window) + "x" + std::to_string(window) +
           " matching window";
  if (image_width < window + disp_min + 2)
    return "disparity range starting at " + std::to_string(disp_min) + " does not fit an image " +
           std::to_string(image_width) + " pixels wide with a " + std::to_string(window) +
           "-pixel window (needs width >= window + DISP_MIN + 2)";
  return std::nullopt;
}

std::uint32_t texture_variance_threshold(int window, std::uint8_t texture_min) {
  const auto n = static_cast<std::uint32_t>(window * window);
  return n * n * texture_min * texture_min;
}

namespace {

// The per-pixel stage; inlined into the row loop (it runs once per pixel of every frame).
[[gnu::always_inline]] inline PixelOut finish_pixel_inline(const PeakSearch& peak, int last_d,
                                                           std::uint32_t variance_l,
                                                           std::uint32_t texture_variance_min,
                                                           const EngineParams& params) {
  PixelOut out;
  if (last_d - params.disp_min < 2) {
    out.flags = kFlagBorder;
    return out;
  }
  const bool low_texture = variance_l == 0 || variance_l < texture_variance_min;
  const int d = peak.best_d;
  if (low_texture) out.flags |= kFlagLowTexture;
  if (last_d < params.disp_max) out.flags |= kFlagTruncated;
  if (d == params.disp_min || d == last_d) {
    out.flags |= kFlagRangeEdge;
    out.disparity16 = static_cast<std::uint16_t>(d << kSubpixelBits);
    return out;
  }
  const Rsqrt left = rsqrt(variance_l);
  const std::int32_t c_peak = normalized_score(peak.best, left);
  const std::int32_t c_minus = normalized_score(peak.best_minus, left);
  const std::int32_t c_plus = normalized_score(peak.best_plus, left);
  const std::int32_t c_second =
      peak.second == kNoPeak ? -kScoreOne : normalized_score(peak.second, left);
  out.disparity16 = static_cast<std::uint16_t>((d << kSubpixelBits) +
                                               subpixel_offset16(c_minus, c_peak, c_plus));
  const std::int32_t curvature = 2 * c_peak - c_minus - c_plus;
  const std::int32_t margin = c_peak - c_second;
  if (margin < (std::int32_t{params.ambiguity_min} << kThresholdShift)) out.flags |= kFlagAmbiguous;
  if (c_peak < (std::int32_t{params.score_min} << kThresholdShift)) out.flags |= kFlagLowScore;
  if (!low_texture)
    out.reliability = std::min(texture_reliability(curvature, c_peak), ambiguity_reliability(margin));
  if (out.flags == 0 && out.reliability >= params.reliability_min) out.flags = kFlagValid;
  return out;
}

}  // namespace

PixelOut finish_pixel(const PeakSearch& peak, int last_d, std::uint32_t variance_l,
                      std::uint32_t texture_variance_min, const EngineParams& params) {
  return finish_pixel_inline(peak, last_d, variance_l, texture_variance_min, params);
}

namespace {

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

DisparityFrame make_frame(int width, int height) {
  return {Plane<std::uint16_t>(width, height), Plane<std::uint8_t>(width, height),
          Plane<std::uint8_t>(width, height, kFlagBorder)};
}

void store(DisparityFrame& frame, int x, int y, const PixelOut& p) {
  frame.disparity16.at(x, y) = p.disparity16;
  frame.reliability.at(x, y) = p.reliability;
  frame.flags.at(x, y) = p.flags;
}

// Computes the output rows [row_begin, row_end) of a frame. The structure is the hardware's:
// column sums over the window's rows, updated recursively as the window moves down one row
// (add the entering row, subtract the leaving one), box sums along the row, one score per
// disparity unit, and a peak tracker that sees the units' scores in disparity order.
template <int Win>
class RowBand {
 public:
  static constexpr int kR = Win / 2;
  static constexpr std::uint32_t kN = Win * Win;

  RowBand(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
          const EngineParams& params)
      : left_(left), right_(right), params_(params), width_(left.width()),
        units_(params.disp_max - params.disp_min + 1),
        texture_min_(texture_variance_threshold(Win, params.texture_min)) {
    const auto w = static_cast<std::size_t>(width_);
    for (auto* v : {&col_sum_l_, &col_sq_l_, &col_sum_r_, &col_sq_r_, &sum_l_, &sum_r_, &var_l_})
      v->assign(w, 0);
    col_lr_.assign(w * units_, 0);
    right_scale_.assign(w, 0);
    for (auto* v : {&score_prev2_, &score_prev_, &score_cur_, &best_, &best_minus_, &best_plus_,
                    &second_, &best_d_})
      v->assign(w, kNoPeak);
  }

  void run(int row_begin, int row_end, DisparityFrame& out) {
    for (int y = row_begin; y < row_end; ++y) {
      if (y == row_begin) init_columns(y); else advance_columns(y);
      compute_row(y, out);
    }
  }

 private:
  std::uint32_t* col_lr(int unit) { return col_lr_.data() + static_cast<std::size_t>(unit) * width_; }

  // Adds image row `y` to every column sum.
  void add_row(int y) {
    const std::uint8_t* l = left_.row(y);
    const std::uint8_t* r = right_.row(y);
    for (int x = 0; x < width_; ++x) {
      const std::uint32_t lv = l[x], rv = r[x];
      col_sum_l_[x] += lv;
      col_sq_l_[x] += lv * lv;
      col_sum_r_[x] += rv;
      col_sq_r_[x] += rv * rv;
    }
    for (int u = 0; u < units_; ++u) {
      const int d = params_.disp_min + u;
      std::uint32_t* __restrict c = col_lr(u) + d;
      const std::uint8_t* __restrict lr = l + d;
      // Column x of unit d pairs left column x with right column x - d (x >= d).
      for (int x = 0; x < width_ - d; ++x) c[x] += std::uint32_t{lr[x]} * r[x];
    }
  }

  void init_columns(int y) {
    std::fill(col_sum_l_.begin(), col_sum_l_.end(), 0u);
    std::fill(col_sq_l_.begin(), col_sq_l_.end(), 0u);
    std::fill(col_sum_r_.begin(), col_sum_r_.end(), 0u);
    std::fill(col_sq_r_.begin(), col_sq_r_.end(), 0u);
    std::fill(col_lr_.begin(), col_lr_.end(), 0u);
    for (int j = y - kR; j <= y + kR; ++j) add_row(j);
  }

  // The window moves down one row: row y + r enters every column sum, row y - r - 1 leaves.
  void advance_columns(int y) {
    const std::uint8_t* l_in = left_.row(y + kR);
    const std::uint8_t* r_in = right_.row(y + kR);
    const std::uint8_t* l_out = left_.row(y - kR - 1);
    const std::uint8_t* r_out = right_.row(y - kR - 1);
    for (int x = 0; x < width_; ++x) {
      const std::uint32_t li = l_in[x], ri = r_in[x], lo = l_out[x], ro = r_out[x];
      col_sum_l_[x] += li - lo;
      col_sq_l_[x] += li * li - lo * lo;
      col_sum_r_[x] += ri - ro;
      col_sq_r_[x] += ri * ri - ro * ro;
    }
    for (int u = 0; u < units_; ++u) {
      const int d = params_.disp_min + u;
      std::uint32_t* __restrict c = col_lr(u) + d;
      const std::uint8_t* __restrict li = l_in + d;
      const std::uint8_t* __restrict lo = l_out + d;
      for (int x = 0; x < width_ - d; ++x)
        c[x] += std::uint32_t{li[x]} * r_in[x] - std::uint32_t{lo[x]} * r_out[x];
    }
  }

  template <typename T>
  static std::uint32_t box(const T* col, int x) {
    std::uint32_t s = 0;
    for (int i = -kR; i <= kR; ++i) s += col[x + i];
    return s;
  }

  void compute_row(int y, DisparityFrame& out) {
    const int x_end = width_ - kR;
    // Left window statistics per pixel; right window normalization per right column.
    for (int x = kR; x < x_end; ++x) {
      sum_l_[x] = box(col_sum_l_.data(), x);
      var_l_[x] = window_variance(kN, sum_l_[x], box(col_sq_l_.data(), x));
      sum_r_[x] = box(col_sum_r_.data(), x);
      right_scale_[x] =
          right_scale(rsqrt(window_variance(kN, sum_r_[x], box(col_sq_r_.data(), x))));
    }
    // Units' scores in disparity order; the tracker looks at unit d - 1 once unit d is known.
    // Three rows rotate: scores at d - 2 ("before"), d - 1 ("here") and d ("after").
    std::fill(score_prev_.begin(), score_prev_.end(), kNoPeak);  // scores at DISP_MIN - 1
    std::fill(best_.begin(), best_.end(), kNoPeak);
    std::fill(second_.begin(), second_.end(), kNoPeak);
    for (int u = 0; u <= units_; ++u) {
      const int d = params_.disp_min + u;
      std::int32_t* __restrict cur = score_cur_.data();
      if (u < units_) {
        const std::uint32_t* __restrict c = col_lr(u);
        const std::uint32_t* __restrict sl = sum_l_.data();
        const std::uint32_t* __restrict sr = sum_r_.data();
        const std::int32_t* __restrict mr = right_scale_.data();
        const int x_first = std::min(d + kR, x_end);
        std::fill(cur, cur + x_first, kNoPeak);
        for (int x = x_first; x < x_end; ++x)
          cur[x] = unit_score(window_covariance(kN, box(c, x), sl[x], sr[x - d]), mr[x - d]);
      } else {
        std::fill(score_cur_.begin(), score_cur_.end(), kNoPeak);  // scores at DISP_MAX + 1
      }
      if (u > 0) track_peaks(d - 1, x_end);
      std::swap(score_prev2_, score_prev_);
      std::swap(score_prev_, score_cur_);
    }
    for (int x = kR; x < x_end; ++x) {
      PeakSearch peak{best_[x], best_minus_[x], best_plus_[x], second_[x], best_d_[x]};
      const int last_d = std::min<int>(params_.disp_max, x - kR);
      store(out, x, y, finish_pixel_inline(peak, last_d, var_l_[x], texture_min_, params_));
    }
  }

  // Disparity d's score is a local maximum when it beats d - 1 and is not beaten by d + 1; the
  // best and second-best local maxima are kept (ties: the smaller disparity stays best).
  // Branch-free so that it vectorizes: every select below is a blend.
  void track_peaks(int d, int x_end) {
    const std::int32_t* __restrict before = score_prev2_.data();
    const std::int32_t* __restrict here = score_prev_.data();
    const std::int32_t* __restrict after = score_cur_.data();
    std::int32_t* __restrict best = best_.data();
    std::int32_t* __restrict best_minus = best_minus_.data();
    std::int32_t* __restrict best_plus = best_plus_.data();
    std::int32_t* __restrict second = second_.data();
    std::int32_t* __restrict best_d = best_d_.data();
#pragma omp simd
    for (int x = kR; x < x_end; ++x) {
      const std::int32_t v = here[x];
      const std::int32_t b = best[x];
      const bool local_max = (v > before[x]) & (v >= after[x]);
      const bool new_best = local_max & (v > b);
      const std::int32_t candidate = local_max ? v : kNoPeak;
      const std::int32_t s = second[x];
      second[x] = new_best ? b : (candidate > s ? candidate : s);
      best_minus[x] = new_best ? before[x] : best_minus[x];
      best_plus[x] = new_best ? after[x] : best_plus[x];
      best_d[x] = new_best ? d : best_d[x];
      best[x] = new_best ? v : b;
    }
  }

  const Plane<std::uint8_t>& left_;
  const Plane<std::uint8_t>& right_;
  const EngineParams params_;
  const int width_;
  const int units_;
  const std::uint32_t texture_min_;
  std::vector<std::uint32_t> col_sum_l_, col_sq_l_, col_sum_r_, col_sq_r_, col_lr_;
  std::vector<std::uint32_t> sum_l_, sum_r_, var_l_;
  std::vector<std::int32_t> right_scale_;
  std::vector<std::int32_t> score_prev2_, score_prev_, score_cur_;
  std::vector<std::int32_t> best_, best_minus_, best_plus_, second_, best_d_;
};

template <int Win>
void compute_bands(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                   const EngineParams& params, int threads, DisparityFrame& out) {
  constexpr int r = Win / 2;
  const int first = r;
  const int last = left.height() - r;  // exclusive
  const int rows = last - first;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::clamp(threads, 1, std::max(1, rows / 8));
  auto band = [&](int i) {
    RowBand<Win> worker(left, right, params);
    worker.run(first + rows * i / threads, first + rows * (i + 1) / threads, out);
  };
  std::vector<std::jthread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(band, i);
  band(0);
}

}  // namespace

DisparityFrame compute_disparity(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                                 const EngineParams& params, int window, int threads) {
  check_inputs(left, right, params, window);
  DisparityFrame out = make_frame(left.width(), left.height());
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
  DisparityFrame out = make_frame(left.width(), left.height());
  const int r = window / 2;
  const auto n = static_cast<std::uint32_t>(window * window);
  const std::uint32_t texture_min = texture_variance_threshold(window, params.texture_min);
  auto stats = [&](const Plane<std::uint8_t>& img, int cx, int cy, std::uint32_t& sum,
                   std::uint32_t& sum_sq) {
    sum = sum_sq = 0;
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x) {
        sum += img.at(x, y);
        sum_sq += std::uint32_t{img.at(x, y)} * img.at(x, y);
      }
  };
  std::vector<std::int32_t> score(kMaxDisparities);
  for (int y = r; y < left.height() - r; ++y) {
    for (int x = r; x < left.width() - r; ++x) {
      const int last_d = std::min<int>(params.disp_max, x - r);
      std::uint32_t sum_l = 0, sq_l = 0;
      stats(left, x, y, sum_l, sq_l);
      const std::uint32_t var_l = window_variance(n, sum_l, sq_l);
      for (int d = params.disp_min; d <= last_d; ++d) {
        std::uint32_t sum_r = 0, sq_r = 0, sum_lr = 0;
        stats(right, x - d, y, sum_r, sq_r);
        for (int j = -r; j <= r; ++j)
          for (int i = -r; i <= r; ++i)
            sum_lr += std::uint32_t{left.at(x + i, y + j)} * right.at(x - d + i, y + j);
        const Rsqrt rr = rsqrt(window_variance(n, sum_r, sq_r));
        score[d] = unit_score(window_covariance(n, sum_lr, sum_l, sum_r), right_scale(rr));
      }
      // Local maxima in disparity order; the first strict maximum is the best, the second the
      // highest of the others.
      auto local_max = [&](int d) {
        return (d == params.disp_min || score[d] > score[d - 1]) &&
               (d == last_d || score[d] >= score[d + 1]);
      };
      PeakSearch peak;
      for (int d = params.disp_min; d <= last_d; ++d) {
        if (local_max(d) && score[d] > peak.best) {
          peak.best = score[d];
          peak.best_d = d;
          peak.best_minus = d > params.disp_min ? score[d - 1] : kNoPeak;
          peak.best_plus = d < last_d ? score[d + 1] : kNoPeak;
        }
      }
      for (int d = params.disp_min; d <= last_d; ++d)
        if (local_max(d) && d != peak.best_d) peak.second = std::max(peak.second, score[d]);
      store(out, x, y, finish_pixel(peak, last_d, var_l, texture_min, params));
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
        out.at(x, y) = static_cast<float>(frame.disparity16.at(x, y)) / (1 << kSubpixelBits);
    }
  return out;
}

}  // namespace stereowalk::hls
