// SPDX-License-Identifier: Apache-2.0
// The rectification map into the FPGA through the serial link (LINK_CMD_MAP_WRITE and the
// rectifier's registers, regmap/stereo_regs.toml): double-buffered, so frames keep running on
// the old map while the new one is written and no frame ever reads a half-written one.
#pragma once

#include <cstdint>

#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/link/link_client.hpp"

namespace stereowalk::rectification {

// Writes both grids into the map buffer that is not active, row by row, then requests the swap
// (RECT_CTRL.SWAP): the first frame to start afterwards uses the whole new map. Before writing,
// it waits (reading RECT_STATUS up to max_polls times) until an earlier swap has happened:
// until then the buffer written is the one about to become active. Throws std::runtime_error
// when no frame started in that time, std::invalid_argument when the map does not fit the
// engine's image size (hls::check_grid), and what LinkClient throws.
void upload_map(link::LinkClient& link, const hls::StereoRectifyMap& map, int width, int height,
                int max_polls = 2000);

// RECT_CTRL.ENABLE through an atomic parameter commit (it is one of the shadowed set): from the
// first frame that starts after it, frames are rectified (or not). Returns FRAME_COUNT then.
std::uint16_t set_rectification(link::LinkClient& link, bool enable);

}  // namespace stereowalk::rectification
