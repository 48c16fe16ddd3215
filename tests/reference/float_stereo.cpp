#include "float_stereo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace stereowalk::reference {

FloatFrame compute_disparity_float(const Plane<std::uint8_t>& left,
                                   const Plane<std::uint8_t>& right,
                                   const hls::EngineParams& params, int window) {
  const int w = left.width();
  const int h = left.height();
  const int r = window / 2;
  const double n = window * window;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FloatFrame out{Plane<int>(w, h, -1), Plane<double>(w, h, nan), Plane<double>(w, h, 0.0),
                 Plane<std::uint8_t>(w, h, hls::kFlagBorder)};
  auto mean_var = [&](const Plane<std::uint8_t>& img, int cx, int cy, double& mean, double& var) {
    double s = 0, q = 0;
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x) {
        s += img.at(x, y);
        q += double(img.at(x, y)) * img.at(x, y);
      }
    mean = s / n;
    var = std::max(0.0, q / n - mean * mean);
  };
  const double minus_inf = -std::numeric_limits<double>::infinity();
  std::vector<double> ncc(hls::kMaxDisparities);
  for (int y = r; y < h - r; ++y) {
    for (int x = r; x < w - r; ++x) {
      const int last_d = std::min<int>(params.disp_max, x - r);
      if (last_d - params.disp_min < 2) continue;
      double mean_l, var_l;
      mean_var(left, x, y, mean_l, var_l);
      for (int d = params.disp_min; d <= last_d; ++d) {
        double mean_r, var_r;
        mean_var(right, x - d, y, mean_r, var_r);
        double cross = 0;
        for (int j = -r; j <= r; ++j)
          for (int i = -r; i <= r; ++i)
            cross += (left.at(x + i, y + j) - mean_l) * (right.at(x - d + i, y + j) - mean_r);
        const double denom = std::sqrt(var_l * var_r) * n;
        ncc[d] = denom > 0 ? cross / denom : 0.0;
      }
      int best_d = params.disp_min;
      double best = minus_inf, second = minus_inf;
      for (int d = params.disp_min; d <= last_d; ++d) {
        const bool beats_before = d == params.disp_min || ncc[d] > ncc[d - 1];
        const bool holds_after = d == last_d || ncc[d] >= ncc[d + 1];
        if (!(beats_before && holds_after)) continue;
        if (ncc[d] > best) {
          second = best;
          best = ncc[d];
          best_d = d;
        } else {
          second = std::max(second, ncc[d]);
        }
      }
      std::uint8_t flags = 0;
      const double sigma_min = params.texture_min;
      const bool low_texture = var_l <= 0 || var_l < sigma_min * sigma_min;
      if (low_texture) flags |= hls::kFlagLowTexture;
      if (last_d < params.disp_max) flags |= hls::kFlagTruncated;
      out.disparity.at(x, y) = best_d;
      if (best_d == params.disp_min || best_d == last_d) {
        out.flags.at(x, y) = flags | hls::kFlagRangeEdge;
        out.subpixel.at(x, y) = best_d;
        continue;
      }
      const double cm = ncc[best_d - 1], c0 = best, cp = ncc[best_d + 1];
      const double den = 2 * c0 - cm - cp;  // curvature: the texture term of the reliability
      const double v_den = c0 - std::min(cm, cp);  // equiangular fit
      out.subpixel.at(x, y) = best_d + (v_den > 0 ? (cp - cm) / (2 * v_den) : 0.0);
      const double margin = c0 - (second == minus_inf ? -1.0 : second);
      if (margin < params.ambiguity_min / 256.0) flags |= hls::kFlagAmbiguous;
      if (c0 < params.score_min / 256.0) flags |= hls::kFlagLowScore;
      // Reliability scales of hls_cpp/README.md: texture = 512 * curvature * peak, ambiguity =
      // 512 * margin, both capped at 255.
      const double rel = low_texture ? 0.0
                                     : std::min({255.0, 512.0 * den * std::max(c0, 0.0),
                                                 512.0 * margin});
      out.reliability.at(x, y) = rel;
      if (flags == 0 && rel >= params.reliability_min) flags = hls::kFlagValid;
      out.flags.at(x, y) = flags;
    }
  }
  return out;
}

}  // namespace stereowalk::reference
