// SPDX-License-Identifier: Apache-2.0
// The sensor's own control loops: automatic gain towards AGC_TARGET and grey-world white
// balance, read back over SCCB as the firmware would.
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "camera_test_util.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::camera {
namespace {

using test::mean_of;
using test::reg;
using test::test_seed;
using test::write;
namespace map = regmap::camera;

constexpr std::uint8_t kAgcOn = map::kCtrlAgcEn.mask();
constexpr std::uint8_t kAwbOn = map::kCtrlAwbEn.mask();

// A dim, textured synthetic scene: levels uniform in [lo, hi].
Plane<std::uint8_t> textured_scene(std::uint64_t seed, int lo, int hi) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> level(lo, hi);
  Plane<std::uint8_t> image(160, 120);
  for (std::size_t i = 0; i < image.size(); ++i)
    image.data()[i] = static_cast<std::uint8_t>(level(rng));
  return image;
}

// A register read over SCCB at time 0, as the firmware sees the sensor's own updates.
std::uint8_t sccb(const CameraSensor& sensor, const regmap::FieldInfo& field) {
  std::uint8_t value = 0;
  EXPECT_TRUE(sensor.sccb_read(field.address, value, 0.0)) << field.reg;
  return value;
}

// Captures until MEAN_LUMA is within `tolerance` of AGC_TARGET; returns the frames taken, or
// max_frames + 1 if it never got there.
int frames_to_target(CameraSensor& sensor, const Plane<std::uint8_t>& scene, int tolerance,
                     int max_frames) {
  const int target = reg(sensor, map::kAgcTarget);
  for (int frame = 1; frame <= max_frames; ++frame) {
    sensor.capture(scene);
    if (std::abs(sccb(sensor, map::kMeanLuma) - target) <= tolerance) return frame;
  }
  return max_frames + 1;
}

TEST(CameraAgc, ConvergesToTheTargetFromBelowAndStaysThere) {
  // Mean ~40 at 1x: the target 110 needs a gain of ~44 (2.75x).
  const auto scene = textured_scene(test_seed(21), 10, 70);
  CameraSensor sensor;
  write(sensor, map::kCtrlAgcEn, kAgcOn);
  const int frames = frames_to_target(sensor, scene, 2, 8);
  std::cout << "AGC reached the target in " << frames << " frames, GAIN "
            << int{sccb(sensor, map::kGain)} << "\n";
  EXPECT_LE(frames, 8);
  // Settled: further frames neither drift nor oscillate.
  const int settled_gain = sccb(sensor, map::kGain);
  EXPECT_NEAR(settled_gain, 16.0 * 110.0 / mean_of(scene), 1.0);
  for (int frame = 0; frame < 5; ++frame) {
    sensor.capture(scene);
    EXPECT_EQ(sccb(sensor, map::kGain), settled_gain);
    EXPECT_NEAR(sccb(sensor, map::kMeanLuma), 110, 2);
  }
}

TEST(CameraAgc, ConvergesFromASaturatedImageToANewTarget) {
  const auto scene = textured_scene(test_seed(22), 30, 90);  // mean ~60
  CameraSensor sensor;
  write(sensor, map::kGain, 128);  // 8x: almost everything saturated
  write(sensor, map::kAgcTarget, 90);
  write(sensor, map::kCtrlAgcEn, kAgcOn);
  const int frames = frames_to_target(sensor, scene, 2, 8);
  std::cout << "AGC came down in " << frames << " frames, GAIN " << int{sccb(sensor, map::kGain)}
            << "\n";
  EXPECT_LE(frames, 8);
  EXPECT_NEAR(sccb(sensor, map::kGain), 16.0 * 90.0 / mean_of(scene), 1.0);
}

TEST(CameraAgc, GainStaysWithinTheMapsRange) {
  struct Case {
    int level, target, expected_gain;
  };
  for (const Case& c : {Case{2, 240, map::kGain.max}, Case{0, 110, map::kGain.max},
                        Case{250, 16, map::kGain.min}}) {
    CameraSensor sensor;
    write(sensor, map::kAgcTarget, static_cast<std::uint8_t>(c.target));
    write(sensor, map::kCtrlAgcEn, kAgcOn);
    const Plane<std::uint8_t> scene(32, 32, static_cast<std::uint8_t>(c.level));
    for (int frame = 0; frame < 12; ++frame) {
      sensor.capture(scene);
      const int gain = sccb(sensor, map::kGain);
      EXPECT_GE(gain, static_cast<int>(map::kGain.min));
      EXPECT_LE(gain, static_cast<int>(map::kGain.max));
    }
    EXPECT_EQ(sccb(sensor, map::kGain), c.expected_gain) << "level " << c.level;
  }
  // An out-of-range GAIN written by the firmware is pulled into range by the first update.
  CameraSensor sensor;
  write(sensor, map::kGain, 250);
  write(sensor, map::kCtrlAgcEn, kAgcOn);
  sensor.capture(Plane<std::uint8_t>(32, 32, 100));
  EXPECT_LE(sccb(sensor, map::kGain), map::kGain.max);
}

TEST(CameraAgc, OffLeavesGainAlone) {
  CameraSensor sensor;
  write(sensor, map::kGain, 20);
  sensor.capture(Plane<std::uint8_t>(32, 32, 10));
  EXPECT_EQ(sccb(sensor, map::kGain), 20);
  EXPECT_EQ(sccb(sensor, map::kAwbRed), 64);
}

TEST(CameraAwb, ConvergesToTheGreyWorldValues) {
  const auto scene = textured_scene(test_seed(23), 20, 200);
  for (const Illuminant& light :
       {kWarmIlluminant, Illuminant{0.8, 1.0, 1.3}, Illuminant{0.6, 1.2, 0.9}}) {
    CameraSensor sensor({.illuminant = light});
    write(sensor, map::kCtrlAwbEn, kAwbOn);
    // Grey world: red and blue gains that equalize the channels to green, in 1/64.
    const auto expected_red = static_cast<int>(std::lround(64.0 * light.green / light.red));
    const auto expected_blue = static_cast<int>(std::lround(64.0 * light.green / light.blue));
    int frames = 0;
    while (frames < 10 && (sccb(sensor, map::kAwbRed) != expected_red ||
                           sccb(sensor, map::kAwbBlue) != expected_blue)) {
      sensor.capture(scene);
      ++frames;
    }
    std::cout << "AWB " << light.red << "/" << light.green << "/" << light.blue << ": "
              << int{sccb(sensor, map::kAwbRed)} << "/" << int{sccb(sensor, map::kAwbBlue)}
              << " after " << frames << " frames\n";
    EXPECT_LE(frames, 8);
    EXPECT_EQ(sccb(sensor, map::kAwbRed), expected_red);
    EXPECT_EQ(sccb(sensor, map::kAwbBlue), expected_blue);
    // Balanced, the picture is the scene again up to the registers' quantization.
    const auto out = sensor.capture(scene);
    EXPECT_NEAR(mean_of(out), mean_of(scene), 0.01 * mean_of(scene));
    EXPECT_EQ(sccb(sensor, map::kAwbRed), expected_red) << "and stays";
  }
}

TEST(CameraAwb, ClampsToTheMapsRange) {
  CameraSensor sensor({.illuminant = {0.1, 1.0, 6.0}});  // asks for 640 / 64 and 10.7 / 64
  write(sensor, map::kCtrlAwbEn, kAwbOn);
  const Plane<std::uint8_t> scene(32, 32, 100);
  for (int frame = 0; frame < 12; ++frame) sensor.capture(scene);
  EXPECT_EQ(sccb(sensor, map::kAwbRed), map::kAwbRed.max);
  EXPECT_EQ(sccb(sensor, map::kAwbBlue), map::kAwbBlue.min);
  // A black frame carries no colour: the balance stays where it was.
  CameraSensor dark({.illuminant = kWarmIlluminant});
  write(dark, map::kCtrlAwbEn, kAwbOn);
  dark.capture(Plane<std::uint8_t>(32, 32, 0));
  EXPECT_EQ(sccb(dark, map::kAwbRed), 64);
  EXPECT_EQ(sccb(dark, map::kAwbBlue), 64);
}

// Both loops on a rendered view of the default scene under warm light, with read noise.
TEST(CameraLoops, AgcAndAwbSettleOnARenderedScene) {
  const std::uint64_t seed = test_seed(24);
  const scene::SensorModel ideal{.noise_sigma = 0.0, .right_gain = 1.0, .right_offset = 0.0,
                                 .supersample = 1};
  const auto pair = scene::render(scene::make_scene("default"), scene::make_head_rig(), ideal, 7);
  CameraSensor sensor({.illuminant = kWarmIlluminant, .read_noise = 1.5, .seed = seed});
  write(sensor, map::kAgcTarget, 128);
  write(sensor, map::kCtrlAgcEn, kAgcOn | kAwbOn);
  for (int frame = 0; frame < 10; ++frame) sensor.capture(pair.left);
  std::cout << "rendered scene mean " << mean_of(pair.left) << ": GAIN "
            << int{sccb(sensor, map::kGain)} << " AWB " << int{sccb(sensor, map::kAwbRed)} << "/"
            << int{sccb(sensor, map::kAwbBlue)} << " MEAN_LUMA "
            << int{sccb(sensor, map::kMeanLuma)} << "\n";
  EXPECT_EQ(sccb(sensor, map::kAwbRed), 51);
  EXPECT_EQ(sccb(sensor, map::kAwbBlue), 91);
  EXPECT_NEAR(sccb(sensor, map::kMeanLuma), 128, 3);
}

}  // namespace
}  // namespace stereowalk::camera
