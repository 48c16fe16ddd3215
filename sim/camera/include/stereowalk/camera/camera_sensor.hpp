// SPDX-License-Identifier: Apache-2.0
// The camera sensor model: one of the stereo head's two CMOS sensors behind its SCCB (I2C-like)
// register interface, as the board firmware sees it. The registers are those of
// regmap/camera_regs.toml (stereowalk::regmap::camera); capture() turns the renderer's image into
// what the sensor sends for the current register settings, then runs the sensor's own automatic
// gain and white balance if enabled.
//
// Image model. The renderer's luma L (0..255) is the scene's radiance as the sensor would report
// it at the reference setting: GAIN 16 (1x), EXPOSURE 128, and the white balance that is grey-world
// correct for the sensor's illuminant. The scene is grey, so under an illuminant (r, g, b) the
// sensor's colour channels see, for c in {R, G, B},
//
//   signal_c = L * illuminant_c * (EXPOSURE / 128) * (GAIN / 16) * awb_c,
//   awb_R = AWB_RED / 64, awb_G = 1, awb_B = AWB_BLUE / 64,
//
// and the sensor outputs their luma, normalized by the illuminant's green and the weights' sum
// so that the reference setting with awb_R = g / r, awb_B = g / b reproduces L exactly:
//
//   Y   = (0.299 signal_R + 0.587 signal_G + 0.114 signal_B) / (g * (0.299 + 0.587 + 0.114))
//   out = clamp(round(Y + read_noise * (GAIN / 16) * n), 0, 255),   n ~ N(0, 1) per pixel,
//
// rounded to nearest with halves up. Channels are not clipped on their own (only the output is).
// The values that enter the image and the loops are the registers clamped to the map's legal
// ranges (GAIN 16..128, EXPOSURE 1..255, AWB 16..255, AGC_TARGET 16..240): the sensor stores whatever is written, like a real one,
// and range checks are the firmware's job, but garbage must not make the model misbehave.
//
// After every frame, MEAN_LUMA = round(mean of out), and
//   CTRL.AGC_EN: GAIN moves 3/4 of the way to GAIN * AGC_TARGET / max(mean, 0.5) (the gain
//                that would give the target if the image were linear; saturation makes it an
//                underestimate, so the loop approaches from either side without overshoot),
//                rounded, at least one step while more than half a step away, within 16..128;
//   CTRL.AWB_EN: AWB_RED / AWB_BLUE move 3/4 of the way to the grey-world values that make the
//                frame's raw channel means equal to green's (64 g / r, 64 g / b for a grey
//                scene), with the same rounding, within 16..255; a black frame changes nothing.
// Damped steps: a frame's statistics are one noisy sample, and real sensors damp their loops so
// the picture does not pump; 3/4 still settles in a handful of frames (4 from 1x to 2.75x).
// GAIN, AWB_* and MEAN_LUMA written by the sensor read back over SCCB like any register.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/regmap/camera_regs.hpp"

namespace stereowalk::camera {

// The light's colour as the sensor's channels respond to it, relative (only ratios matter).
struct Illuminant {
  double red = 1.0;
  double green = 1.0;
  double blue = 1.0;
};

inline constexpr Illuminant kNeutralIlluminant{1.0, 1.0, 1.0};
inline constexpr Illuminant kWarmIlluminant{1.25, 1.0, 0.70};  // incandescent-like indoor light

struct SensorOptions {
  Illuminant illuminant = kNeutralIlluminant;
  // Std of the Gaussian read noise in output levels at GAIN 16; it scales with GAIN (the
  // analog gain amplifies it with the signal). 0: noise-free, exactly reproducible images.
  double read_noise = 0.0;
  // Noise of frame k is a pure function of (seed, k, pixel): the same seed gives the same frames.
  std::uint64_t seed = 1;
  // After a CTRL.SOFT_RESET write the sensor does not answer on SCCB for this long.
  double reset_time_s = 1e-3;
};

// One register as dump() reports it.
struct RegisterValue {
  std::string_view name;
  std::uint8_t address;
  std::uint8_t value;
};

class CameraSensor {
 public:
  static constexpr std::size_t kRegisterCount = regmap::camera::kRegisters.size();

  // Throws std::invalid_argument for an illuminant that is not finite and positive, a negative
  // or non-finite read noise or reset time.
  explicit CameraSensor(const SensorOptions& options = {});

  // SCCB transactions at simulated time now_s (seconds). They return false (no ACK) for an
  // address outside the map and while the sensor restarts after a soft reset; reads leave
  // `value` untouched then. A write to a read-only register is acknowledged and ignored; CTRL's
  // unused bits read 0; every other value is stored as written, without range checks. Writing
  // CTRL with SOFT_RESET set (acknowledged) puts every register back to its reset value, the
  // other CTRL bits of that write included, and starts the silent reset_time_s.
  bool sccb_write(std::uint8_t reg, std::uint8_t value, double now_s);
  bool sccb_read(std::uint8_t reg, std::uint8_t& value, double now_s) const;

  // The register's current value regardless of time (for tests and tools); nullopt if unmapped.
  std::optional<std::uint8_t> read_register(std::uint8_t reg) const;
  // Every register in address order.
  std::array<RegisterValue, kRegisterCount> dump() const;

  // One frame of the scene (the renderer's luma, see the image model above; render it with an
  // ideal scene::SensorModel, noise 0, gain 1, offset 0, as this adds the sensor's response),
  // then the frame's statistics update MEAN_LUMA and, if enabled, GAIN and AWB_RED / AWB_BLUE.
  // Throws std::invalid_argument for an empty image.
  Plane<std::uint8_t> capture(const Plane<std::uint8_t>& scene_luma);

  // Frames captured so far; frame k's noise comes from (seed, k). A soft reset does not restart
  // it: it counts frames since power-on.
  std::uint64_t frame_count() const { return frame_count_; }
  const SensorOptions& options() const { return options_; }

 private:
  std::uint32_t field(const regmap::FieldInfo& info) const;
  void set_field(const regmap::FieldInfo& info, std::uint32_t value);
  void reset_registers();
  bool answers(double now_s) const { return !(now_s < silent_until_s_); }

  SensorOptions options_;
  std::array<std::uint8_t, kRegisterCount> registers_{};  // by index in kRegisters
  // No SCCB answers before this time (soft reset); a fresh sensor answers at any time.
  double silent_until_s_ = -std::numeric_limits<double>::infinity();
  std::uint64_t frame_count_ = 0;
};

}  // namespace stereowalk::camera
