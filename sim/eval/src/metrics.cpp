// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace stereowalk::eval {

namespace {

// The ratios from the counts and sums.
DisparityMetrics finish(DisparityMetrics m) {
  if (m.scored > 0) {
    m.density = double(m.estimated) / double(m.scored);
    m.bad1_all = double(m.bad1_pixels + (m.scored - m.estimated)) / double(m.scored);
  }
  if (m.estimated > 0) {
    m.bad1 = double(m.bad1_pixels) / double(m.estimated);
    m.bad2 = double(m.bad2_pixels) / double(m.estimated);
  }
  if (m.subpixel_pixels > 0) {
    m.rms = std::sqrt(m.subpixel_sq / double(m.subpixel_pixels));
    m.mean_abs = m.subpixel_abs / double(m.subpixel_pixels);
  }
  return m;
}

}  // namespace

DisparityMetrics evaluate_disparity(const Plane<float>& estimate, const Plane<float>& truth,
                                    const Plane<std::uint8_t>& mask, float max_truth) {
  if (estimate.width() != truth.width() || estimate.height() != truth.height())
    throw std::invalid_argument("estimate and ground truth differ in size");
  if (!mask.empty() && (mask.width() != truth.width() || mask.height() != truth.height()))
    throw std::invalid_argument("mask and ground truth differ in size");
  DisparityMetrics m;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const float t = truth.at(x, y);
      if (!std::isfinite(t) || t > max_truth) continue;
      if (!mask.empty() && mask.at(x, y) == 0) continue;
      ++m.scored;
      const float e = estimate.at(x, y);
      if (!std::isfinite(e)) continue;
      ++m.estimated;
      const double err = std::abs(double(e) - t);
      if (err > 1.0) ++m.bad1_pixels;
      if (err > 2.0) ++m.bad2_pixels;
      if (err <= 1.0) {
        ++m.subpixel_pixels;
        m.subpixel_sq += err * err;
        m.subpixel_abs += err;
      }
    }
  return finish(m);
}

DisparityMetrics pool(const std::vector<DisparityMetrics>& parts) {
  DisparityMetrics m;
  for (const DisparityMetrics& p : parts) {
    m.scored += p.scored;
    m.estimated += p.estimated;
    m.bad1_pixels += p.bad1_pixels;
    m.bad2_pixels += p.bad2_pixels;
    m.subpixel_pixels += p.subpixel_pixels;
    m.subpixel_sq += p.subpixel_sq;
    m.subpixel_abs += p.subpixel_abs;
  }
  return finish(m);
}

PairedSubpixel paired_subpixel_rms(const Plane<float>& a, const Plane<float>& b,
                                   const Plane<float>& truth, const Plane<std::uint8_t>& mask,
                                   float max_truth) {
  if (a.width() != truth.width() || a.height() != truth.height() || b.width() != truth.width() ||
      b.height() != truth.height())
    throw std::invalid_argument("estimates and ground truth differ in size");
  PairedSubpixel p;
  double sq_a = 0.0, sq_b = 0.0;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const float t = truth.at(x, y);
      if (!std::isfinite(t) || t > max_truth || (!mask.empty() && mask.at(x, y) == 0)) continue;
      const double ea = std::abs(double(a.at(x, y)) - t), eb = std::abs(double(b.at(x, y)) - t);
      if (!(ea <= 1.0 && eb <= 1.0)) continue;  // also rejects non-finite estimates
      ++p.pixels;
      sq_a += ea * ea;
      sq_b += eb * eb;
    }
  if (p.pixels > 0) {
    p.rms_a = std::sqrt(sq_a / double(p.pixels));
    p.rms_b = std::sqrt(sq_b / double(p.pixels));
  }
  return p;
}

}  // namespace stereowalk::eval
