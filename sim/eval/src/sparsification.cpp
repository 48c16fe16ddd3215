// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/sparsification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace stereowalk::eval {

ConfidenceRanking::ConfidenceRanking(const std::vector<double>& confidence,
                                     const std::vector<bool>& bad) {
  if (confidence.size() != bad.size())
    throw std::invalid_argument("ConfidenceRanking: confidence and bad differ in length");
  for (double c : confidence)
    if (std::isnan(c)) throw std::invalid_argument("ConfidenceRanking: a confidence is NaN");
  std::vector<std::size_t> order(confidence.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return confidence[a] > confidence[b]; });
  long n = 0, n_bad = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    ++n;
    n_bad += bad[order[i]] ? 1 : 0;
    if (i + 1 == order.size() || confidence[order[i + 1]] != confidence[order[i]]) {
      ends_.push_back(n);
      bad_.push_back(n_bad);
    }
  }
}

double ConfidenceRanking::bad_among_top(double count) const {
  if (!(count > 0.0) || ends_.empty()) return 0.0;
  if (count >= static_cast<double>(ends_.back())) return static_cast<double>(bad_.back());
  // The group the selection ends in: the first whose end reaches `count`.
  const auto it = std::lower_bound(ends_.begin(), ends_.end(), count,
                                   [](long end, double c) { return static_cast<double>(end) < c; });
  const auto g = static_cast<std::size_t>(it - ends_.begin());
  const long start = g == 0 ? 0 : ends_[g - 1];
  const long bad_before = g == 0 ? 0 : bad_[g - 1];
  const double group_rate =
      static_cast<double>(bad_[g] - bad_before) / static_cast<double>(ends_[g] - start);
  return static_cast<double>(bad_before) + (count - static_cast<double>(start)) * group_rate;
}

double ConfidenceRanking::bad_rate_of_top(double count) const {
  if (!(count > 0.0) || ends_.empty()) return std::numeric_limits<double>::quiet_NaN();
  count = std::min(count, static_cast<double>(size()));
  return bad_among_top(count) / count;
}

namespace {

std::vector<bool> bad_flags(const std::vector<ScoredEstimate>& pixels) {
  std::vector<bool> bad(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) bad[i] = pixels[i].abs_error > kBadThreshold;
  return bad;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

ConfidenceRanking rank_by_confidence(const std::vector<ScoredEstimate>& pixels) {
  std::vector<double> confidence(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) confidence[i] = pixels[i].confidence;
  return ConfidenceRanking(confidence, bad_flags(pixels));
}

Sparsification sparsify(const std::vector<ScoredEstimate>& pixels, int steps) {
  if (steps < 1) throw std::invalid_argument("sparsify: steps must be positive");
  const ConfidenceRanking by_confidence = rank_by_confidence(pixels);
  std::vector<double> neg_error(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) neg_error[i] = -pixels[i].abs_error;
  const ConfidenceRanking by_error(neg_error, bad_flags(pixels));
  Sparsification s;
  s.pixels = static_cast<long>(pixels.size());
  for (int i = 1; i <= steps; ++i) {
    const double q = static_cast<double>(i) / steps;
    // i == steps takes every pixel exactly (no rounding of n * q).
    const double count = i == steps ? static_cast<double>(s.pixels)
                                    : static_cast<double>(s.pixels) * i / steps;
    s.fraction.push_back(q);
    s.curve.push_back(by_confidence.bad_rate_of_top(count));
    s.oracle.push_back(by_error.bad_rate_of_top(count));
  }
  s.area = mean(s.curve);
  s.oracle_area = mean(s.oracle);
  return s;
}

double engine_confidence(std::uint8_t flags, std::uint8_t reliability) {
  return ((flags & hls::kFlagValid) != 0 ? 256.0 : 0.0) + reliability;
}

std::vector<ScoredEstimate> engine_estimates(const hls::DisparityFrame& frame,
                                             const Plane<float>& truth,
                                             const Plane<std::uint8_t>& mask, float max_truth) {
  const Plane<float> disparity = hls::disparity_to_float(frame, 0);
  if (disparity.width() != truth.width() || disparity.height() != truth.height())
    throw std::invalid_argument("engine_estimates: frame and ground truth differ in size");
  if (!mask.empty() && (mask.width() != truth.width() || mask.height() != truth.height()))
    throw std::invalid_argument("engine_estimates: mask and ground truth differ in size");
  std::vector<ScoredEstimate> out;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const float t = truth.at(x, y);
      if (!std::isfinite(t) || t > max_truth) continue;
      if (!mask.empty() && mask.at(x, y) == 0) continue;
      const float e = disparity.at(x, y);
      if (!std::isfinite(e)) continue;
      out.push_back({engine_confidence(frame.flags.at(x, y), frame.reliability.at(x, y)),
                     std::abs(double(e) - t)});
    }
  return out;
}

}  // namespace stereowalk::eval
