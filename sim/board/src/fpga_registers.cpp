// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/board/fpga_registers.hpp"

#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::board {

namespace rm = regmap;

namespace {
// kFields holds copies of the named fields: compare where they are, not their addresses.
bool same(const rm::FieldInfo& a, const rm::FieldInfo& b) {
  return a.address == b.address && a.lsb == b.lsb;
}
}  // namespace

FpgaRegisters::FpgaRegisters(int window, int num_units, int band_rows)
    : window_(window), num_units_(num_units), band_rows_(band_rows) {
  for (const auto& f : rm::kFields)
    if (f.access == rm::Access::kReadWrite)
      stored_[f.address] = static_cast<std::uint8_t>(stored_[f.address] | (f.reset << f.lsb));
  active_mode_ = static_cast<int>(rm::kOutputMode.reset);
}

unsigned FpgaRegisters::field(std::uint8_t address, unsigned lsb, unsigned width) const {
  return (stored_[address] >> lsb) & ((1u << width) - 1u);
}

bool FpgaRegisters::enabled() const {
  return field(rm::kCtrlEnable.address, rm::kCtrlEnable.lsb, rm::kCtrlEnable.width) != 0;
}

// The engine's value of an ro field the hardware drives.
unsigned FpgaRegisters::hardware_field(const rm::FieldInfo& f) const {
  if (same(f, rm::kStatusInFrame)) return in_frame_;
  if (same(f, rm::kStatusParamsPending)) return pending_;
  if (same(f, rm::kStatusOverflow)) return overflow_;
  if (same(f, rm::kStatusSyncLost)) return sync_lost_;
  if (same(f, rm::kStatusParamsRejected)) return rejected_;
  if (same(f, rm::kFrameCountLo)) return frames_done_ & 0xFFu;
  if (same(f, rm::kFrameCountHi)) return frame_count_hi_latch_;
  if (same(f, rm::kWindow)) return static_cast<unsigned>(window_);
  if (same(f, rm::kNumUnits)) return static_cast<unsigned>(num_units_);
  if (same(f, rm::kRectStatusSwapPending)) return swap_pending_;
  if (same(f, rm::kRectStatusActiveMap)) return static_cast<unsigned>(active_map_);
  if (same(f, rm::kRectBandRows)) return static_cast<unsigned>(band_rows_);
  return 0;
}

std::uint8_t FpgaRegisters::peek(std::uint8_t address) const {
  unsigned v = 0;
  for (const auto& f : rm::kFields) {
    if (f.address != address) continue;
    unsigned fv = 0;
    switch (f.access) {
      case rm::Access::kReadWrite: fv = field(address, f.lsb, f.width); break;
      case rm::Access::kWrite1Pulse: fv = 0; break;
      case rm::Access::kReadOnly: fv = f.constant ? f.reset : hardware_field(f); break;
    }
    v |= (fv << f.lsb) & f.mask();
  }
  return static_cast<std::uint8_t>(v);
}

std::uint8_t FpgaRegisters::read(std::uint8_t address) {
  const std::uint8_t v = peek(address);
  if (address == rm::kFrameCountLo.address)
    frame_count_hi_latch_ = static_cast<std::uint8_t>(frames_done_ >> 8);
  return v;
}

void FpgaRegisters::write(std::uint8_t address, std::uint8_t value) {
  for (const auto& f : rm::kFields) {
    if (f.address != address) continue;
    if (f.access == rm::Access::kReadWrite) {
      stored_[address] = static_cast<std::uint8_t>((stored_[address] & ~f.mask()) | (value & f.mask()));
      if (f.shadowed) pending_ = true;
    } else if (f.access == rm::Access::kWrite1Pulse && (value & f.mask()) != 0) {
      if (same(f, rm::kCtrlSoftReset)) {
        overflow_ = sync_lost_ = rejected_ = false;
        in_frame_ = false;
      } else if (same(f, rm::kMapCtrlSwap)) {
        swap_pending_ = true;
      }
    }
  }
  if (address == rm::kMapAddrLo.address || address == rm::kMapAddrHi.address) {
    map_pointer_ = field(rm::kMapAddrHi.address, rm::kMapAddrHi.lsb, rm::kMapAddrHi.width) << 8 |
                   field(rm::kMapAddrLo.address, rm::kMapAddrLo.lsb, rm::kMapAddrLo.width);
  } else if (address == rm::kMapData.address) {
    map_ram_[static_cast<std::size_t>(1 - active_map_)][map_pointer_] = value;
    map_pointer_ = (map_pointer_ + 1) % kMapBytes;
  }
}

bool FpgaRegisters::frame_start() {
  // The rectifier swaps at every frame start the camera makes, taken by the engine or not.
  if (swap_pending_) {
    active_map_ = 1 - active_map_;
    swap_pending_ = false;
  }
  if (!enabled()) return false;
  in_frame_ = true;
  auto get = [&](const rm::FieldInfo& f) { return field(f.address, f.lsb, f.width); };
  if (get(rm::kCtrlParamHold) != 0) return true;
  pending_ = false;
  bool ok = true;
  auto legal = [&](const rm::FieldInfo& f) {
    const unsigned v = get(f);
    return v >= f.min && v <= f.max;
  };
  for (const auto& f : hls::kEngineParamFields) ok = ok && legal(*f.info);
  ok = ok && legal(rm::kOutputMode) && legal(rm::kRectCtrlEnable);
  ok = ok && get(rm::kDispMax) >= get(rm::kDispMin) + rm::kDispRangeMinGap;
  if (!ok) {
    rejected_ = true;
    return true;
  }
  for (const auto& f : hls::kEngineParamFields)
    active_.*f.member = static_cast<std::uint8_t>(get(*f.info));
  active_mode_ = static_cast<int>(get(rm::kOutputMode));
  rect_enabled_ = get(rm::kRectCtrlEnable) != 0;
  return true;
}

std::optional<hls::StereoRectifyMap> FpgaRegisters::frame_map(int width, int height) const {
  if (!rect_enabled_) return std::nullopt;
  hls::StereoRectifyMap map = hls::StereoRectifyMap::identity(width, height);
  const std::vector<std::uint8_t>& ram = map_ram_[static_cast<std::size_t>(active_map_)];
  const auto i16 = [&ram](int at) {
    return static_cast<std::int16_t>(ram[static_cast<std::size_t>(at)] |
                                     ram[static_cast<std::size_t>(at + 1)] << 8);
  };
  for (int gy = 0; gy < map.left.rows; ++gy)
    for (int gx = 0; gx < map.left.columns; ++gx) {
      const int at = hls::rect_map_address(gx, gy);
      const auto n = static_cast<std::size_t>(gy * map.left.columns + gx);
      map.left.source_x[n] = i16(at);
      map.left.source_y[n] = i16(at + 2);
      map.right.source_x[n] = i16(at + 4);
      map.right.source_y[n] = i16(at + 6);
    }
  return map;
}

void FpgaRegisters::frame_done() {
  in_frame_ = false;
  ++frames_done_;
}

}  // namespace stereowalk::board
