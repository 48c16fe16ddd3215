// SPDX-License-Identifier: Apache-2.0
// The stereo engine's register block as software: what rtl/stereo_engine.sv and the generated
// stereo_regs.sv do with bus reads and writes and at frame starts, from the register map's
// tables (regmap/stereo_regs.toml). The model engine's registers on the simulated board, the
// firmware tests' FPGA, and the co-simulation's expectation of the RTL.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::board {

class FpgaRegisters {
 public:
  FpgaRegisters(int window, int num_units, int band_rows = hls::kRectDefaultBandRows);

  // A bus cycle. Reads of ro fields return the engine's state; FRAME_COUNT_LO latches _HI;
  // writes to ro fields are ignored, only the bits of writable fields are stored, a w1p field
  // acts and reads 0, a shadowed field sets STATUS.PARAMS_PENDING. MAP_ADDR_LO/HI set the map
  // pointer, MAP_DATA stores its byte in the map buffer that is not active and advances it.
  std::uint8_t read(std::uint8_t address);
  void write(std::uint8_t address, std::uint8_t value);
  // The value a read would return, without the FRAME_COUNT latch side effect.
  std::uint8_t peek(std::uint8_t address) const;

  // A frame starts: unless CTRL.PARAM_HOLD is set, the shadowed set becomes the frame's if it
  // is consistent (ranges, DISP_MAX >= DISP_MIN + 2), else STATUS.PARAMS_REJECTED and the
  // previous set stays (RECT_CTRL.ENABLE is one of the set). A requested map swap happens at
  // every frame start, whatever the hold and CTRL.ENABLE. Returns false when CTRL.ENABLE is 0
  // (the engine skips the frame; nothing else changes).
  bool frame_start();
  void frame_done();  // FRAME_COUNT + 1, IN_FRAME clear
  void set_sync_lost() { sync_lost_ = true; }
  void set_overflow() { overflow_ = true; }

  const hls::EngineParams& active_params() const { return active_; }
  int active_mode() const { return active_mode_; }
  bool enabled() const;
  std::uint16_t frame_count() const { return frames_done_; }
  // The frame's rectification: the active map buffer's grids when RECT_CTRL.ENABLE was taken
  // as 1 at its start, else nullopt (the frame passes through).
  std::optional<hls::StereoRectifyMap> frame_map(int width, int height) const;
  int band_rows() const { return band_rows_; }

 private:
  unsigned field(std::uint8_t address, unsigned lsb, unsigned width) const;
  unsigned hardware_field(const regmap::FieldInfo& f) const;
  std::array<std::uint8_t, 256> stored_{};  // the bits of rw fields
  int window_;
  int num_units_;
  int band_rows_;
  // The map RAM: two buffers of 8 KiB (the map pointer's range), the active one read by frames.
  static constexpr int kMapBytes = 1 << 13;
  std::array<std::vector<std::uint8_t>, 2> map_ram_{std::vector<std::uint8_t>(kMapBytes),
                                                    std::vector<std::uint8_t>(kMapBytes)};
  unsigned map_pointer_ = 0;
  int active_map_ = 0;
  bool swap_pending_ = false;
  bool rect_enabled_ = false;  // the frame's RECT_CTRL.ENABLE
  hls::EngineParams active_ = hls::EngineParams::defaults();
  int active_mode_ = 0;
  bool pending_ = false;
  bool in_frame_ = false;
  bool overflow_ = false;
  bool sync_lost_ = false;
  bool rejected_ = false;
  std::uint16_t frames_done_ = 0;
  std::uint8_t frame_count_hi_latch_ = 0;
};

}  // namespace stereowalk::board
