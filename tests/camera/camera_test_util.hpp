// SPDX-License-Identifier: Apache-2.0
// Shared helpers of the camera sensor tests.
#pragma once

#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/camera/camera_sensor.hpp"
#include "stereowalk/hls/plane.hpp"

namespace stereowalk::camera::test {

using stereowalk::test::test_seed;
namespace map = regmap::camera;

// Independent uniform levels 0..255 (a 64x48 image holds every level many times over).
inline Plane<std::uint8_t> random_image(std::uint64_t seed, int width = 64, int height = 48) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> level(0, 255);
  Plane<std::uint8_t> image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(x, y) = static_cast<std::uint8_t>(level(rng));
  return image;
}

// A register's value, asserting that the address is mapped.
inline std::uint8_t reg(const CameraSensor& sensor, const regmap::FieldInfo& field) {
  const auto value = sensor.read_register(field.address);
  EXPECT_TRUE(value.has_value()) << field.reg;
  return value.value_or(0);
}

// Writes a whole register at time 0 and requires the ACK.
inline void write(CameraSensor& sensor, const regmap::FieldInfo& field, std::uint8_t value) {
  ASSERT_TRUE(sensor.sccb_write(field.address, value, 0.0)) << field.reg;
}

inline double mean_of(const Plane<std::uint8_t>& image) {
  double sum = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) sum += image.data()[i];
  return sum / static_cast<double>(image.size());
}

}  // namespace stereowalk::camera::test
