// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/camera/camera_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stereowalk/scene/noise.hpp"

namespace stereowalk::camera {

namespace {

namespace map = regmap::camera;
using regmap::Access;
using regmap::FieldInfo;

// BT.601 luma weights of the sensor's R, G, B channels.
constexpr double kLumaRed = 0.299;
constexpr double kLumaGreen = 0.587;
constexpr double kLumaBlue = 0.114;

// The register values of unity gain, exposure and white balance (the reference setting).
constexpr double kUnityGain = 16.0;
constexpr double kReferenceExposure = 128.0;
constexpr double kUnityAwb = 64.0;

// AGC and AWB move this fraction of the way to their goal per frame (damped, see the header).
constexpr double kLoopDamping = 0.75;

// SOFT_RESET is the map's only action bit; sccb_write() handles it by name.
static_assert(std::count_if(map::kFields.begin(), map::kFields.end(), [](const FieldInfo& f) {
                return f.access == Access::kWrite1Pulse;
              }) == 1 && map::kCtrlSoftReset.access == Access::kWrite1Pulse);

constexpr std::optional<std::size_t> register_index(std::uint8_t address) {
  for (std::size_t i = 0; i < map::kRegisters.size(); ++i) {
    if (map::kRegisters[i].address == address) return i;
  }
  return std::nullopt;
}

// The bits of a register that an SCCB write stores: its rw fields. Read-only and constant
// fields keep their value, w1p bits act and read 0, unused bits read 0.
constexpr std::uint8_t writable_mask(std::uint8_t address) {
  std::uint8_t mask = 0;
  for (const FieldInfo& f : map::kFields) {
    if (f.address == address && f.access == Access::kReadWrite)
      mask = static_cast<std::uint8_t>(mask | f.mask());
  }
  return mask;
}

// A register's value as the image model uses it: within the map's legal range.
double effective(std::uint32_t value, const FieldInfo& info) {
  return static_cast<double>(std::clamp(value, info.min, info.max));
}

// Rounded to nearest, halves up (the image model's and MEAN_LUMA's rounding), within 0..255.
std::uint8_t to_level(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::floor(value + 0.5), 0.0, 255.0));
}

// The next value of a register that a control loop drives towards `goal`: kLoopDamping of the
// way, rounded, but at least one step while the goal is more than half a step away (else the
// loop would stall up to 1 / kLoopDamping steps short of it), within the field's range.
std::uint32_t damped_step(double current, double goal, const FieldInfo& info) {
  const double lo = info.min;
  const double hi = info.max;
  const double target = std::clamp(goal, lo, hi);
  double next = std::round(current + kLoopDamping * (target - current));
  if (next == current && std::abs(target - current) > 0.5) next += target > current ? 1.0 : -1.0;
  return static_cast<std::uint32_t>(std::clamp(next, lo, hi));
}

void validate(const SensorOptions& options) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("camera::CameraSensor: " + what);
  };
  const Illuminant& light = options.illuminant;
  for (const double channel : {light.red, light.green, light.blue}) {
    if (!(std::isfinite(channel) && channel > 0.0))
      fail("illuminant channels must be finite and positive, got " + std::to_string(channel));
  }
  if (!(std::isfinite(options.read_noise) && options.read_noise >= 0.0))
    fail("read noise must be finite and >= 0, got " + std::to_string(options.read_noise));
  if (!(std::isfinite(options.reset_time_s) && options.reset_time_s >= 0.0))
    fail("reset time must be finite and >= 0, got " + std::to_string(options.reset_time_s));
}

}  // namespace

CameraSensor::CameraSensor(const SensorOptions& options) : options_(options) {
  validate(options_);
  reset_registers();
}

void CameraSensor::reset_registers() {
  registers_.fill(0);
  for (const FieldInfo& f : map::kFields) set_field(f, f.reset);
}

std::uint32_t CameraSensor::field(const FieldInfo& info) const {
  const std::uint8_t value = registers_[*register_index(info.address)];
  return static_cast<std::uint32_t>((value & info.mask()) >> info.lsb);
}

void CameraSensor::set_field(const FieldInfo& info, std::uint32_t value) {
  std::uint8_t& reg = registers_[*register_index(info.address)];
  const auto bits = static_cast<std::uint8_t>((value << info.lsb) & info.mask());
  reg = static_cast<std::uint8_t>((reg & ~info.mask()) | bits);
}

bool CameraSensor::sccb_write(std::uint8_t reg, std::uint8_t value, double now_s) {
  if (!answers(now_s)) return false;
  const auto index = register_index(reg);
  if (!index) return false;
  if (reg == map::kCtrlSoftReset.address && (value & map::kCtrlSoftReset.mask()) != 0) {
    reset_registers();
    silent_until_s_ = now_s + options_.reset_time_s;
    return true;
  }
  const std::uint8_t mask = writable_mask(reg);
  registers_[*index] = static_cast<std::uint8_t>((registers_[*index] & ~mask) | (value & mask));
  return true;
}

bool CameraSensor::sccb_read(std::uint8_t reg, std::uint8_t& value, double now_s) const {
  if (!answers(now_s)) return false;
  const auto current = read_register(reg);
  if (!current) return false;
  value = *current;
  return true;
}

std::optional<std::uint8_t> CameraSensor::read_register(std::uint8_t reg) const {
  const auto index = register_index(reg);
  if (!index) return std::nullopt;
  return registers_[*index];
}

std::array<RegisterValue, CameraSensor::kRegisterCount> CameraSensor::dump() const {
  std::array<RegisterValue, kRegisterCount> out{};
  for (std::size_t i = 0; i < kRegisterCount; ++i)
    out[i] = {map::kRegisters[i].name, map::kRegisters[i].address, registers_[i]};
  return out;
}

Plane<std::uint8_t> CameraSensor::capture(const Plane<std::uint8_t>& scene_luma) {
  if (scene_luma.empty()) throw std::invalid_argument("camera::CameraSensor::capture: empty image");

  const double gain = effective(field(map::kGain), map::kGain);
  const double exposure = effective(field(map::kExposure), map::kExposure);
  const double awb_red = effective(field(map::kAwbRed), map::kAwbRed);
  const double awb_blue = effective(field(map::kAwbBlue), map::kAwbBlue);
  const Illuminant& light = options_.illuminant;

  // Each channel's signal per unit of scene luma (a grey scene: the same L in every channel).
  const double exposure_gain = (exposure / kReferenceExposure) * (gain / kUnityGain);
  const double red_per_luma = exposure_gain * light.red * (awb_red / kUnityAwb);
  const double green_per_luma = exposure_gain * light.green;
  const double blue_per_luma = exposure_gain * light.blue * (awb_blue / kUnityAwb);
  // Same summation order as the channel luma below, so the reference setting of a neutral
  // illuminant gives exactly 1 (the weights' double sum is 1 - 2^-53, not 1).
  const double weight_sum = kLumaRed * 1.0 + kLumaGreen * 1.0 + kLumaBlue * 1.0;
  const double output_per_luma =
      exposure_gain *
      (kLumaRed * (light.red * (awb_red / kUnityAwb)) + kLumaGreen * light.green +
       kLumaBlue * (light.blue * (awb_blue / kUnityAwb))) /
      (light.green * weight_sum);

  // The noise-free output of each input level, then per-pixel noise on top.
  std::array<double, 256> output_of_level{};
  for (std::size_t level = 0; level < output_of_level.size(); ++level)
    output_of_level[level] = static_cast<double>(level) * output_per_luma;
  const double noise_sigma = options_.read_noise * (gain / kUnityGain);
  const std::uint64_t frame_seed =
      scene::noise::hash(options_.seed, static_cast<std::int64_t>(frame_count_), 0x63616d);

  const int width = scene_luma.width();
  const int height = scene_luma.height();
  Plane<std::uint8_t> out(width, height);
  std::uint64_t scene_sum = 0;
  std::uint64_t output_sum = 0;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in_row = scene_luma.row(y);
    std::uint8_t* out_row = out.row(y);
    for (int x = 0; x < width; ++x) {
      double value = output_of_level[in_row[x]];
      if (noise_sigma > 0.0) value += noise_sigma * scene::noise::gaussian(frame_seed, x, y);
      out_row[x] = to_level(value);
      scene_sum += in_row[x];
      output_sum += out_row[x];
    }
  }
  ++frame_count_;

  const double pixels = static_cast<double>(out.size());
  const double mean = static_cast<double>(output_sum) / pixels;
  set_field(map::kMeanLuma, to_level(mean));

  if (field(map::kCtrlAgcEn) != 0) {
    // The gain that would bring a linear image's mean to the target; a black frame asks for
    // the most gain (the floor keeps the ratio finite).
    const double target = effective(field(map::kAgcTarget), map::kAgcTarget);
    const double goal = gain * target / std::max(mean, 0.5);
    set_field(map::kGain, damped_step(gain, goal, map::kGain));
  }
  if (field(map::kCtrlAwbEn) != 0 && scene_sum > 0) {
    // Grey world on the raw channel means (before the output clip): scale red and blue so that
    // their means equal green's.
    const double scene_mean = static_cast<double>(scene_sum) / pixels;
    const double red_mean = scene_mean * red_per_luma;
    const double green_mean = scene_mean * green_per_luma;
    const double blue_mean = scene_mean * blue_per_luma;
    set_field(map::kAwbRed, damped_step(awb_red, awb_red * green_mean / red_mean, map::kAwbRed));
    set_field(map::kAwbBlue,
              damped_step(awb_blue, awb_blue * green_mean / blue_mean, map::kAwbBlue));
  }
  return out;
}

}  // namespace stereowalk::camera
