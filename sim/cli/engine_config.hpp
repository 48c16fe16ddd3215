// SPDX-License-Identifier: Apache-2.0
// Loading the engine's parameter set from a JSON file of register values.
#pragma once

#include <filesystem>

#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::cli {

// What the engine is compared with (evaluate, match --repeat): OpenCV's matchers at their
// defaults but for these two, from the engine's first disparity on (block 7 whatever the
// engine's window).
inline constexpr int kBaselineDisparities = 64;
inline constexpr int kBaselineBlock = 7;

struct EngineConfig {
  hls::EngineParams params = hls::EngineParams::defaults();
  int window = hls::kDefaultWindow;
};

// {"disp_offset": 0, "disp_min": 0, "disp_max": 63, "uniqueness": 22, "lr_max_diff": 2,
//  "reliability_min": 0, "window": 9}: any subset; keys are the register names of
// regmap/stereo_regs.toml in lower case (hls::kEngineParamFields). Throws InputError naming the file, key and problem.
EngineConfig load_engine_config(const std::filesystem::path& path);

// The disparities the engine searches with these parameters (DISP_MIN..DISP_MAX). The one place
// that says so: scoring against ground truth counts only true disparities up to `max` (what the
// engine can reach), the OpenCV baselines start at `min`, the colour maps end at `max`.
struct SearchedRange {
  int min = 0;
  int max = 0;
};
SearchedRange searched_range(const hls::EngineParams& params);

}  // namespace stereowalk::cli
