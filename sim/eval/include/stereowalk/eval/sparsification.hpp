// SPDX-License-Identifier: Apache-2.0
// Sparsification: how a method's error falls as it keeps only the pixels it trusts most. The
// pixels are ranked by the method's own confidence; the curve is the bad-1 rate among the top q
// of them for q = 1/steps .. 1, and the oracle's curve ranks the same pixels by their true error
// (the best any confidence could do). Area = mean of the curve over its q's.
#pragma once

#include <cstdint>
#include <vector>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::eval {

// One pixel that carries an estimate: how much its method trusts it (higher = kept first) and
// how far it is from the truth, px.
struct ScoredEstimate {
  double confidence = 0.0;
  double abs_error = 0.0;
};

// Pixels ordered by confidence, descending. Pixels of equal confidence are one tie group; a
// selection that cuts through a group takes the group's bad rate for the part it takes (the
// mean over every order of the ties), so no result depends on the order the pixels came in.
class ConfidenceRanking {
 public:
  // bad[i]: pixel i is wrong. The two vectors have the same length (else std::invalid_argument).
  ConfidenceRanking(const std::vector<double>& confidence, const std::vector<bool>& bad);
  long size() const { return ends_.empty() ? 0 : ends_.back(); }
  // Bad pixels among the `count` most confident (count is clamped to 0..size(); a fraction of a
  // group counts its share).
  double bad_among_top(double count) const;
  // bad_among_top(count) / count; NaN when count <= 0.
  double bad_rate_of_top(double count) const;

 private:
  std::vector<long> ends_;  // pixels up to the end of each group (cumulative)
  std::vector<long> bad_;   // bad pixels up to the end of each group (cumulative)
};

inline constexpr int kSparsificationSteps = 20;  // q = 0.05, 0.10, ..., 1.00
inline constexpr double kBadThreshold = 1.0;      // bad-1: |error| > 1 px

struct Sparsification {
  long pixels = 0;              // pixels ranked
  std::vector<double> fraction;  // q
  std::vector<double> curve;     // bad-1 among the top q by confidence
  std::vector<double> oracle;    // bad-1 among the top q by true error
  double area = 0.0;             // mean of curve (NaN without pixels)
  double oracle_area = 0.0;      // mean of oracle
  double ratio() const { return area / oracle_area; }  // inf when the oracle's area is 0
};

// bad = abs_error > kBadThreshold. The oracle's curve is <= the curve at every q.
Sparsification sparsify(const std::vector<ScoredEstimate>& pixels,
                        int steps = kSparsificationSteps);

// The confidence ranking of the same pixels (for other selections than the curve's q's).
ConfidenceRanking rank_by_confidence(const std::vector<ScoredEstimate>& pixels);

// The engine's confidence of a pixel: VALID first, then reliability (0..255): one number that
// sorts the same way, (VALID ? 256 : 0) + reliability.
double engine_confidence(std::uint8_t flags, std::uint8_t reliability);

// Every scored pixel (finite truth <= max_truth, mask nonzero or no mask: the pixels
// evaluate_disparity scores) where the engine computed a disparity (hls::disparity_to_float(
// frame, 0) finite: not BORDER, not RANGE_EDGE), with its confidence and error. Row-major order.
std::vector<ScoredEstimate> engine_estimates(const hls::DisparityFrame& frame,
                                             const Plane<float>& truth,
                                             const Plane<std::uint8_t>& mask, float max_truth);

}  // namespace stereowalk::eval
