// SPDX-License-Identifier: Apache-2.0
// The sensor's image model against closed forms computed here, independently of the model's
// code: exact integer expectations where gain and exposure are powers-of-two fractions, and a
// half-level bound where the white balance's tint is not.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>

#include <gtest/gtest.h>

#include "camera_test_util.hpp"

namespace stereowalk::camera {
namespace {

using test::mean_of;
using test::random_image;
using test::reg;
using test::test_seed;
using test::write;
namespace map = regmap::camera;

// Luma of a grey scene level under an illuminant and white balance, normalized to green (the
// header's formula, written out here from the BT.601 weights).
double tint_factor(const Illuminant& light, double awb_red, double awb_blue) {
  return (0.299 * light.red * awb_red / 64.0 + 0.587 * light.green +
          0.114 * light.blue * awb_blue / 64.0) /
         light.green;
}

// Every pixel is the scene level times `factor`, rounded (within half a level plus a little
// for floating point), or saturated.
void expect_scaled(const Plane<std::uint8_t>& scene, const Plane<std::uint8_t>& out,
                   double factor) {
  ASSERT_EQ(out.width(), scene.width());
  ASSERT_EQ(out.height(), scene.height());
  int failures = 0;
  for (int y = 0; y < scene.height(); ++y) {
    for (int x = 0; x < scene.width(); ++x) {
      const double expected = scene.at(x, y) * factor;
      const bool ok = expected >= 254.5 ? out.at(x, y) == 255
                                        : std::abs(out.at(x, y) - expected) <= 0.5 + 1e-9;
      if (!ok && ++failures <= 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << "): scene " << int{scene.at(x, y)}
                      << " x " << factor << " = " << expected << ", got " << int{out.at(x, y)};
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(CameraImage, ReferenceSettingReproducesTheInputExactly) {
  const auto scene = random_image(test_seed(11));
  CameraSensor sensor;
  EXPECT_EQ(sensor.capture(scene), scene);
  // Explicitly written reference values, a second frame: still exact.
  write(sensor, map::kGain, 16);
  write(sensor, map::kExposure, 128);
  EXPECT_EQ(sensor.capture(scene), scene);
  EXPECT_EQ(sensor.frame_count(), 2u);
}

TEST(CameraImage, GreyWorldBalanceUnderATintedLightReproducesTheInputToTheRounding) {
  const auto scene = random_image(test_seed(12));
  CameraSensor sensor({.illuminant = kWarmIlluminant});
  // The grey-world white balance, quantized to the registers' 1/64.
  const double awb_red = std::round(64.0 * 1.0 / 1.25);  // 51
  const double awb_blue = std::round(64.0 * 1.0 / 0.70);  // 91
  write(sensor, map::kAwbRed, static_cast<std::uint8_t>(awb_red));
  write(sensor, map::kAwbBlue, static_cast<std::uint8_t>(awb_blue));
  const auto out = sensor.capture(scene);
  const double factor = tint_factor(kWarmIlluminant, awb_red, awb_blue);
  EXPECT_NEAR(factor, 1.0, 0.002);  // only the registers' quantization is left
  expect_scaled(scene, out, factor);
  for (std::size_t i = 0; i < out.size(); ++i)
    ASSERT_LE(std::abs(out.data()[i] - scene.data()[i]), 1) << i;
}

TEST(CameraImage, GainScalesTheSignalUntilSaturation) {
  const auto scene = random_image(test_seed(13));
  for (const int gain : {16, 24, 32, 64, 128}) {
    CameraSensor sensor;
    write(sensor, map::kGain, static_cast<std::uint8_t>(gain));
    const auto out = sensor.capture(scene);
    int saturated = 0;
    for (int y = 0; y < scene.height(); ++y) {
      for (int x = 0; x < scene.width(); ++x) {
        // L * gain / 16 rounded half up, in integers, then the output's clamp.
        const int expected = std::min(255, (scene.at(x, y) * gain + 8) / 16);
        ASSERT_EQ(out.at(x, y), expected) << "gain " << gain << " scene " << int{scene.at(x, y)};
        saturated += expected == 255 ? 1 : 0;
      }
    }
    if (gain == 32) {
      // Gain 32 doubles every level below 128 and saturates the upper half.
      EXPECT_GT(saturated, static_cast<int>(scene.size()) / 3);
      EXPECT_LT(saturated, static_cast<int>(scene.size()) * 2 / 3);
    }
  }
}

TEST(CameraImage, ExposureScalesTheSignal) {
  const auto scene = random_image(test_seed(14));
  for (const int exposure : {1, 64, 128, 200, 255}) {
    CameraSensor sensor;
    write(sensor, map::kExposure, static_cast<std::uint8_t>(exposure));
    const auto out = sensor.capture(scene);
    for (int y = 0; y < scene.height(); ++y) {
      for (int x = 0; x < scene.width(); ++x) {
        // Exposure 64 halves: (L + 1) / 2, rounded half up.
        const int expected = std::min(255, (scene.at(x, y) * exposure + 64) / 128);
        ASSERT_EQ(out.at(x, y), expected) << "exposure " << exposure;
      }
    }
  }
}

TEST(CameraImage, WrongWhiteBalanceTintsLumaByThePredictedFactor) {
  const auto scene = random_image(test_seed(15));
  struct Case {
    Illuminant light;
    int awb_red, awb_blue;
  };
  for (const Case& c : {Case{kNeutralIlluminant, 128, 64}, Case{kNeutralIlluminant, 64, 32},
                        Case{kNeutralIlluminant, 16, 255}, Case{kWarmIlluminant, 64, 64},
                        Case{{0.8, 1.1, 1.3}, 90, 40}}) {
    CameraSensor sensor({.illuminant = c.light});
    write(sensor, map::kAwbRed, static_cast<std::uint8_t>(c.awb_red));
    write(sensor, map::kAwbBlue, static_cast<std::uint8_t>(c.awb_blue));
    const double factor = tint_factor(c.light, c.awb_red, c.awb_blue);
    SCOPED_TRACE(::testing::Message() << "awb " << c.awb_red << "/" << c.awb_blue << " factor "
                                      << factor);
    expect_scaled(scene, sensor.capture(scene), factor);
  }
  // Warm light at the neutral reset balance: the picture is 4 % too bright (red's weight).
  EXPECT_NEAR(tint_factor(kWarmIlluminant, 64, 64), 1.04055, 1e-9);
}

TEST(CameraImage, OutOfRangeRegistersImageAsTheNearestLegalValue) {
  const auto scene = random_image(test_seed(16));
  struct Case {
    const regmap::FieldInfo& field;
    std::uint8_t garbage, legal;
  };
  for (const Case& c : {Case{map::kGain, 0, 16}, Case{map::kGain, 255, 128},
                        Case{map::kExposure, 0, 1}, Case{map::kAwbRed, 3, 16},
                        Case{map::kAwbBlue, 0, 16}}) {
    CameraSensor garbage({.illuminant = kWarmIlluminant});
    CameraSensor legal({.illuminant = kWarmIlluminant});
    write(garbage, c.field, c.garbage);
    write(legal, c.field, c.legal);
    EXPECT_EQ(garbage.capture(scene), legal.capture(scene)) << c.field.reg << " " << int{c.garbage};
    EXPECT_EQ(reg(garbage, c.field), c.garbage) << "the register keeps what was written";
  }
}

TEST(CameraImage, MeanLumaIsTheLastFramesRoundedMean) {
  const auto scene = random_image(test_seed(17));
  CameraSensor sensor;
  EXPECT_EQ(reg(sensor, map::kMeanLuma), 0);
  for (const int gain : {16, 20, 40, 128}) {
    write(sensor, map::kGain, static_cast<std::uint8_t>(gain));
    const auto out = sensor.capture(scene);
    EXPECT_EQ(reg(sensor, map::kMeanLuma), static_cast<int>(std::floor(mean_of(out) + 0.5)))
        << "gain " << gain;
  }
}

TEST(CameraNoise, IsDeterministicPerSeedAndFrame) {
  const std::uint64_t seed = test_seed(18);
  const Plane<std::uint8_t> scene(96, 64, 100);
  const SensorOptions options{.read_noise = 2.0, .seed = seed};
  CameraSensor a(options);
  CameraSensor b(options);
  CameraSensor other({.read_noise = 2.0, .seed = seed + 1});
  const auto a0 = a.capture(scene);
  const auto a1 = a.capture(scene);
  EXPECT_EQ(b.capture(scene), a0);
  EXPECT_EQ(b.capture(scene), a1);
  EXPECT_NE(a0, a1) << "each frame has its own noise";
  EXPECT_NE(other.capture(scene), a0) << "each seed has its own noise";
  EXPECT_NE(a0, scene);
}

// Output std on a flat grey scene at several gains. 352x288 pixels estimate a std to 0.22 %
// (1 / sqrt(2 N)) and the mean to sigma / 318: the 4 % and 0.5-level tolerances are more than
// ten standard errors, so no seed makes this fail by chance.
TEST(CameraNoise, StdScalesWithGain) {
  const std::uint64_t seed = test_seed(19);
  constexpr double kReadNoise = 3.0;
  constexpr int kLevel = 40;
  const Plane<std::uint8_t> scene(352, 288, kLevel);
  double std_at_unity = 0.0;
  for (const int gain : {16, 32, 64}) {
    CameraSensor sensor({.read_noise = kReadNoise, .seed = seed});
    write(sensor, map::kGain, static_cast<std::uint8_t>(gain));
    const auto out = sensor.capture(scene);
    const double mean = mean_of(out);
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) sum_sq += std::pow(out.data()[i] - mean, 2);
    const double std_dev = std::sqrt(sum_sq / static_cast<double>(out.size() - 1));
    // Read noise amplified with the signal, plus the rounding's 1/12 (Sheppard's correction).
    const double sigma = kReadNoise * gain / 16.0;
    const double expected_std = std::sqrt(sigma * sigma + 1.0 / 12.0);
    std::cout << "gain " << gain << ": mean " << mean << " std " << std_dev << " (expected "
              << expected_std << ")\n";
    EXPECT_NEAR(mean, kLevel * gain / 16.0, 0.5) << "gain " << gain;
    EXPECT_NEAR(std_dev / expected_std, 1.0, 0.04) << "gain " << gain;
    if (gain == 16) {
      std_at_unity = std_dev;
    } else {
      EXPECT_NEAR(std_dev / std_at_unity, gain / 16.0, 0.08 * gain / 16.0) << "gain " << gain;
    }
  }
}

}  // namespace
}  // namespace stereowalk::camera
