#include "stereowalk/eval/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace stereowalk::eval {

DisparityMetrics evaluate_disparity(const Plane<float>& estimate, const Plane<float>& truth,
                                    const Plane<std::uint8_t>& mask, float max_truth) {
  if (estimate.width() != truth.width() || estimate.height() != truth.height())
    throw std::invalid_argument("estimate and ground truth differ in size");
  if (!mask.empty() && (mask.width() != truth.width() || mask.height() != truth.height()))
    throw std::invalid_argument("mask and ground truth differ in size");
  DisparityMetrics m;
  long bad1 = 0, bad2 = 0, good = 0;
  double sq = 0.0, abs_sum = 0.0;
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
      if (err > 1.0) ++bad1;
      if (err > 2.0) ++bad2;
      if (err <= 1.0) {
        ++good;
        sq += err * err;
        abs_sum += err;
      }
    }
  if (m.scored > 0) {
    m.density = double(m.estimated) / double(m.scored);
    m.bad1_all = double(bad1 + (m.scored - m.estimated)) / double(m.scored);
  }
  if (m.estimated > 0) {
    m.bad1 = double(bad1) / double(m.estimated);
    m.bad2 = double(bad2) / double(m.estimated);
  }
  if (good > 0) {
    m.rms = std::sqrt(sq / double(good));
    m.mean_abs = abs_sum / double(good);
  }
  return m;
}

}  // namespace stereowalk::eval
