// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/rectification/map_upload.hpp"

#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "stereowalk/rectification/rectify_map.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::rectification {

namespace rm = regmap;

void upload_map(link::LinkClient& link, const hls::StereoRectifyMap& map, int width, int height,
                int max_polls) {
  for (const hls::RectifyGrid* grid : {&map.left, &map.right})
    if (const auto problem = hls::check_grid(*grid, width, height))
      throw std::invalid_argument("rectification::upload_map: " + *problem);
  int polls = 0;
  while (link.read_register(rm::kRectStatusSwapPending.address) &
         rm::kRectStatusSwapPending.mask()) {
    if (++polls >= max_polls)
      throw std::runtime_error("rectification::upload_map: the engine started no frame in " +
                               std::to_string(max_polls) +
                               " status reads, so the last map's swap is still pending");
  }
  for (int gy = 0; gy < map.left.rows; ++gy) {
    const std::string row = map_row_bytes(map, gy);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(row.data());
    link.write_map(static_cast<std::uint16_t>(hls::rect_map_address(0, gy)),
                   std::span<const std::uint8_t>(bytes, row.size()));
  }
  link.write_register(rm::kMapCtrlSwap.address,
                      static_cast<std::uint8_t>(rm::kMapCtrlSwap.mask()));
}

std::uint16_t set_rectification(link::LinkClient& link, bool enable) {
  const std::array<std::pair<std::uint8_t, std::uint8_t>, 1> set{
      {{static_cast<std::uint8_t>(rm::kRectCtrlEnable.address),
        static_cast<std::uint8_t>(enable ? rm::kRectCtrlEnable.mask() : 0u)}}};
  return link.commit(set);
}

}  // namespace stereowalk::rectification
