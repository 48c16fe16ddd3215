// SPDX-License-Identifier: Apache-2.0
#include "census_reference.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

namespace stereowalk::reference {

namespace {

constexpr int kRadius = 3;                 // census window 7 x 7
constexpr int kSide = 2 * kRadius + 1;
using Code = std::bitset<kSide * kSide - 1>;

// Stage 1: the neighbours in raster order over the 7 x 7 window with the centre left out; bit i
// of a code is neighbour i brighter than the centre.
struct Offset {
  int dx, dy;
};
std::vector<Offset> census_offsets() {
  std::vector<Offset> out;
  for (int i = 0; i < kSide * kSide; ++i)
    if (i != kSide * kSide / 2) out.push_back({i % kSide - kRadius, i / kSide - kRadius});
  return out;
}

// Codes where the 7 x 7 window fits, all-zero elsewhere (never read by a cost below).
std::vector<Code> census(const Plane<std::uint8_t>& img) {
  const int w = img.width(), h = img.height();
  const std::vector<Offset> offsets = census_offsets();
  std::vector<Code> out(static_cast<std::size_t>(w) * h);
  for (int y = kRadius; y + kRadius < h; ++y)
    for (int x = kRadius; x + kRadius < w; ++x) {
      Code& c = out[static_cast<std::size_t>(y) * w + x];
      for (std::size_t i = 0; i < offsets.size(); ++i)
        c[i] = img.at(x + offsets[i].dx, y + offsets[i].dy) > img.at(x, y);
    }
  return out;
}

// One (cost, disparity) candidate; sorting orders by cost, then by the smaller disparity.
using Candidate = std::pair<long, int>;

// Stage 4: 16 * num / (2 den) rounded half away from zero. In double the quotient of these small
// integers is exact at every half and at least 1/(2 den) away from one otherwise, so std::round
// (halves away from zero) rounds the exact value.
int v_fit_offset16(long cm, long cb, long cp) {
  const long num = cm - cp;
  const long den = std::max(cm, cp) - cb;
  if (den == 0) return 0;
  return static_cast<int>(std::round(8.0 * static_cast<double>(num) / static_cast<double>(den)));
}

}  // namespace

hls::DisparityFrame compute_disparity_reference(const Plane<std::uint8_t>& left,
                                                const Plane<std::uint8_t>& right,
                                                const hls::EngineParams& params, int window) {
  const int w = left.width(), h = left.height();
  const int a = window / 2;
  const int q = kRadius + a;  // reach: census radius + window radius
  const int lo = params.disp_offset + params.disp_min;
  const int hi = params.disp_offset + params.disp_max;
  const int levels = hi - lo + 1;
  const std::vector<Code> cl = census(left), cr = census(right);
  auto pix = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };

  // Stage 2: volume[(d - lo)][y][x] = sum over the window's offsets (i, j) of the Hamming
  // distance at (x + i, y + j), for every pixel with a window (q from each edge) and x - d >= q;
  // -1 elsewhere.
  const std::size_t plane = static_cast<std::size_t>(w) * h;
  std::vector<long> volume(plane * levels, -1);
  auto cost = [&](int x, int d, int y) -> long& { return volume[(d - lo) * plane + pix(x, y)]; };
  std::vector<long> hamming(plane);
  for (int d = lo; d <= hi; ++d) {
    for (int y = kRadius; y + kRadius < h; ++y)
      for (int x = kRadius + d; x + kRadius < w; ++x)
        hamming[pix(x, y)] = static_cast<long>((cl[pix(x, y)] ^ cr[pix(x - d, y)]).count());
    for (int y = q; y < h - q; ++y)
      for (int x = std::max(q, q + d); x < w - q; ++x) cost(x, d, y) = 0;
    for (int j = -a; j <= a; ++j)
      for (int i = -a; i <= a; ++i)
        for (int y = q; y < h - q; ++y)
          for (int x = std::max(q, q + d); x < w - q; ++x)
            cost(x, d, y) += hamming[pix(x + i, y + j)];
  }

  hls::DisparityFrame out{Plane<std::uint16_t>(w, h, 0), Plane<std::uint8_t>(w, h, 0),
                          Plane<std::uint8_t>(w, h, hls::kFlagBorder), params.disp_offset};
  std::vector<Candidate> candidates;
  std::vector<int> right_best(static_cast<std::size_t>(w));
  for (int y = q; y < h - q; ++y) {
    // Stage 5: right pixel xr's best disparity over the diagonal cost(xr + d, d) of the left
    // pixels that were computed (xr + d <= w - 1 - q), by sorting.
    for (int xr = q; xr < w - q; ++xr) {
      candidates.clear();
      for (int d = lo; d <= hi && xr + d <= w - 1 - q; ++d)
        candidates.push_back({cost(xr + d, d, y), d});
      std::sort(candidates.begin(), candidates.end());
      right_best[xr] = candidates.empty() ? -1 : candidates.front().second;
    }
    for (int x = q; x < w - q; ++x) {
      const int last_d = std::min(hi, x - q);
      if (last_d - lo < 2) continue;  // BORDER: fewer than three candidates
      // Stage 3: best = first after sorting; second = the first at least 2 levels from it.
      candidates.clear();
      for (int d = lo; d <= last_d; ++d) candidates.push_back({cost(x, d, y), d});
      std::sort(candidates.begin(), candidates.end());
      const auto [cb, b] = candidates.front();
      long c2 = hls::kCostNone;
      for (const auto& [c, d] : candidates)
        if (std::abs(d - b) >= 2) {
          c2 = c;
          break;
        }
      std::uint8_t flags = last_d < hi ? hls::kFlagTruncated : 0;
      if (b == lo || b == last_d) {
        out.disparity16.at(x, y) = static_cast<std::uint16_t>(16 * (b - params.disp_offset));
        out.flags.at(x, y) = flags | hls::kFlagRangeEdge;
        continue;
      }
      out.disparity16.at(x, y) = static_cast<std::uint16_t>(
          16 * (b - params.disp_offset) + v_fit_offset16(cost(x, b - 1, y), cb, cost(x, b + 1, y)));
      if (std::abs(b - right_best[x - b]) > params.lr_max_diff) flags |= hls::kFlagLrMismatch;
      // Stage 6: (c2 - cb) / c2 <= UNIQUENESS / 256, cross-multiplied.
      // No second candidate (three levels, the best in the middle): nothing vouches for it.
      const bool none = c2 == hls::kCostNone;
      if (none || 256 * (c2 - cb) <= long{params.uniqueness} * c2) flags |= hls::kFlagAmbiguous;
      const long reliability = none ? 0 : std::min(255L, (c2 - cb) / 4);
      out.reliability.at(x, y) = static_cast<std::uint8_t>(reliability);
      if (flags == 0 || flags == hls::kFlagTruncated)
        if (reliability >= params.reliability_min) flags |= hls::kFlagValid;
      out.flags.at(x, y) = flags;
    }
  }
  return out;
}

}  // namespace stereowalk::reference
