// SPDX-License-Identifier: Apache-2.0
// A second implementation of hls_cpp/README.md, stages 1 to 6, written apart from the model and
// in another shape: the whole cost volume from explicit loops over the window's offsets, then
// every minimum (best, second, the right view's best) by sorting the candidates. It shares no
// stage function with hls_cpp/ (only the flag bits and kCostNone, the spec's output codes), so
// a misreading of the spec in one of them shows up as a difference. Slow and plain on purpose.
#pragma once

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::reference {

// The frame the engine must produce for this pair; the inputs are assumed valid (params.check
// passes), as the model checks them.
hls::DisparityFrame compute_disparity_reference(const Plane<std::uint8_t>& left,
                                                const Plane<std::uint8_t>& right,
                                                const hls::EngineParams& params, int window);

}  // namespace stereowalk::reference
