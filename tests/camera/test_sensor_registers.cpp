// SPDX-License-Identifier: Apache-2.0
// The sensor's registers and SCCB behaviour against regmap/camera_regs.toml.
#include <cstdint>
#include <stdexcept>

#include <gtest/gtest.h>

#include "camera_test_util.hpp"

namespace stereowalk::camera {
namespace {

using test::map::kRegisters;
using test::reg;
using test::write;
namespace map = regmap::camera;

bool is_mapped(int address) {
  for (const auto& r : kRegisters)
    if (r.address == address) return true;
  return false;
}

// The map's reset value of a whole register: its fields' resets in place.
std::uint8_t map_reset(std::uint8_t address) {
  unsigned value = 0;
  for (const auto& f : map::kFields)
    if (f.address == address) value |= f.reset << f.lsb;
  return static_cast<std::uint8_t>(value);
}

TEST(CameraRegisters, ResetValuesEqualTheMap) {
  const CameraSensor sensor;
  for (const auto& f : map::kFields) {
    const std::uint8_t value = reg(sensor, f);
    EXPECT_EQ((value & f.mask()) >> f.lsb, f.reset) << f.reg << "." << f.name;
  }
  EXPECT_EQ(reg(sensor, map::kChipId), map::kBlockId);
  EXPECT_EQ(reg(sensor, map::kVersion), map::kBlockVersion);
  EXPECT_EQ(reg(sensor, map::kGain), 16);
  EXPECT_EQ(reg(sensor, map::kExposure), 128);
  EXPECT_EQ(reg(sensor, map::kAwbRed), 64);
  EXPECT_EQ(reg(sensor, map::kAwbBlue), 64);

  const auto registers = sensor.dump();
  ASSERT_EQ(registers.size(), kRegisters.size());
  for (std::size_t i = 0; i < registers.size(); ++i) {
    EXPECT_EQ(registers[i].name, kRegisters[i].name);
    EXPECT_EQ(registers[i].address, kRegisters[i].address);
    EXPECT_EQ(registers[i].value, map_reset(kRegisters[i].address)) << kRegisters[i].name;
    std::uint8_t over_sccb = 0xA5;
    EXPECT_TRUE(sensor.sccb_read(kRegisters[i].address, over_sccb, 0.0));
    EXPECT_EQ(over_sccb, registers[i].value);
  }
}

TEST(CameraRegisters, UnmappedAddressesGetNoAck) {
  CameraSensor sensor;
  int mapped = 0;
  for (int address = 0; address < 256; ++address) {
    const auto a = static_cast<std::uint8_t>(address);
    std::uint8_t value = 0x5A;
    const bool read_ack = sensor.sccb_read(a, value, 0.0);
    const bool write_ack = sensor.sccb_write(a, 0x00, 0.0);
    EXPECT_EQ(read_ack, is_mapped(address)) << address;
    EXPECT_EQ(write_ack, is_mapped(address)) << address;
    EXPECT_EQ(sensor.read_register(a).has_value(), is_mapped(address)) << address;
    if (!read_ack) {
      EXPECT_EQ(value, 0x5A) << "a NACKed read must leave the value alone";
    }
    mapped += is_mapped(address) ? 1 : 0;
  }
  EXPECT_EQ(mapped, static_cast<int>(kRegisters.size()));
  // Writing 0 everywhere changed only the rw registers; the constants survived.
  EXPECT_EQ(reg(sensor, map::kChipId), map::kBlockId);
  EXPECT_EQ(reg(sensor, map::kVersion), map::kBlockVersion);
}

TEST(CameraRegisters, ReadOnlyWritesAreAcknowledgedAndIgnored) {
  CameraSensor sensor;
  for (const auto& f : {map::kChipId, map::kVersion, map::kMeanLuma}) {
    EXPECT_TRUE(sensor.sccb_write(f.address, 0x3C, 0.0)) << f.reg;
    EXPECT_EQ(reg(sensor, f), f.reset) << f.reg;
  }
  // MEAN_LUMA is the sensor's to set, and a write doesn't disturb it either.
  sensor.capture(Plane<std::uint8_t>(8, 8, 77));
  EXPECT_EQ(reg(sensor, map::kMeanLuma), 77);
  write(sensor, map::kMeanLuma, 3);
  EXPECT_EQ(reg(sensor, map::kMeanLuma), 77);
}

TEST(CameraRegisters, ValuesAreStoredAsWrittenWithoutRangeChecks) {
  CameraSensor sensor;
  for (const auto& f : {map::kGain, map::kExposure, map::kAwbRed, map::kAwbBlue, map::kAgcTarget}) {
    for (const int value : {0, 1, static_cast<int>(f.min) - 1, static_cast<int>(f.max) + 1, 255}) {
      if (value < 0 || value > 255) continue;
      write(sensor, f, static_cast<std::uint8_t>(value));
      EXPECT_EQ(reg(sensor, f), value) << f.reg;
    }
  }
  // CTRL stores its two enables; its unused bits read 0.
  write(sensor, map::kCtrlAgcEn, 0x7F);
  EXPECT_EQ(reg(sensor, map::kCtrlAgcEn), map::kCtrlAgcEn.mask() | map::kCtrlAwbEn.mask());
  write(sensor, map::kCtrlAgcEn, 0x02);
  EXPECT_EQ(reg(sensor, map::kCtrlAgcEn), map::kCtrlAwbEn.mask());
}

TEST(CameraRegisters, SoftResetRestoresResetValuesAndSilencesTheSensorForOneMillisecond) {
  CameraSensor sensor;
  const auto fresh = sensor.dump();
  constexpr double kResetAt = 2.0;
  ASSERT_TRUE(sensor.sccb_write(map::kGain.address, 40, 1.0));
  ASSERT_TRUE(sensor.sccb_write(map::kExposure.address, 200, 1.0));
  ASSERT_TRUE(sensor.sccb_write(map::kAwbBlue.address, 99, 1.0));
  ASSERT_TRUE(sensor.sccb_write(map::kAgcTarget.address, 50, 1.0));
  ASSERT_TRUE(sensor.sccb_write(map::kCtrlAgcEn.address, 0x03, 1.0));
  sensor.capture(Plane<std::uint8_t>(8, 8, 30));
  ASSERT_NE(reg(sensor, map::kMeanLuma), 0);

  // The reset write itself is acknowledged; its other CTRL bits are lost in the reset.
  ASSERT_TRUE(sensor.sccb_write(map::kCtrlSoftReset.address,
                                map::kCtrlSoftReset.mask() | map::kCtrlAgcEn.mask(), kResetAt));
  std::uint8_t value = 0;
  for (const double dt : {0.0, 1e-6, 0.5e-3, 0.999e-3}) {
    EXPECT_FALSE(sensor.sccb_read(map::kChipId.address, value, kResetAt + dt)) << dt;
    EXPECT_FALSE(sensor.sccb_write(map::kGain.address, 77, kResetAt + dt)) << dt;
  }
  // Writes while restarting were not taken.
  const double after = kResetAt + 1.001e-3;
  for (const auto& r : fresh) {
    ASSERT_TRUE(sensor.sccb_read(r.address, value, after)) << r.name;
    EXPECT_EQ(value, r.value) << r.name;
  }
  EXPECT_TRUE(sensor.sccb_write(map::kGain.address, 48, after));
  EXPECT_EQ(reg(sensor, map::kGain), 48);
  // SOFT_RESET is a pulse: it reads 0.
  EXPECT_EQ(reg(sensor, map::kCtrlSoftReset) & map::kCtrlSoftReset.mask(), 0);
}

TEST(CameraRegisters, ResetTimeIsAnOption) {
  CameraSensor sensor({.reset_time_s = 5e-3});
  ASSERT_TRUE(sensor.sccb_write(map::kCtrlSoftReset.address, 0x80, 0.0));
  std::uint8_t value = 0;
  EXPECT_FALSE(sensor.sccb_read(map::kChipId.address, value, 4.9e-3));
  EXPECT_TRUE(sensor.sccb_read(map::kChipId.address, value, 5.1e-3));
  EXPECT_EQ(value, map::kBlockId);
}

TEST(CameraRegisters, InvalidOptionsThrow) {
  EXPECT_THROW(CameraSensor({.illuminant = {0.0, 1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(CameraSensor({.illuminant = {1.0, -1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(CameraSensor({.read_noise = -1.0}), std::invalid_argument);
  EXPECT_THROW(CameraSensor({.reset_time_s = -1e-3}), std::invalid_argument);
  CameraSensor sensor;
  EXPECT_THROW(sensor.capture(Plane<std::uint8_t>()), std::invalid_argument);
}

}  // namespace
}  // namespace stereowalk::camera
