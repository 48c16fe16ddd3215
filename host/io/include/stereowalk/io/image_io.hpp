// SPDX-License-Identifier: Apache-2.0
// Reading camera images and writing 8-bit and false-colour PNGs.
#pragma once

#include <cstdint>
#include <filesystem>

#include "stereowalk/hls/plane.hpp"

namespace stereowalk::io {

// PNG, PGM, PPM or JPEG; colour becomes luma (ITU-R BT.601 weights, as OpenCV's BGR2GRAY).
// Throws IoError naming the file when it is missing or cannot be decoded.
Plane<std::uint8_t> read_luma(const std::filesystem::path& path);

// Reads a gray image without conversion of depth: 8- or 16-bit (masks, ground truth PGMs).
Plane<std::uint16_t> read_gray16(const std::filesystem::path& path);

void write_png(const std::filesystem::path& path, const Plane<std::uint8_t>& image);

// RGB image, 3 bytes per pixel in R, G, B order.
struct Rgb {
  std::uint8_t r, g, b;
  bool operator==(const Rgb&) const = default;
};
void write_png(const std::filesystem::path& path, const Plane<Rgb>& image);

// False colour of a disparity map: 0 .. max_disparity over the jet colour map, non-finite black.
Plane<Rgb> colorize_disparity(const Plane<float>& disparity, float max_disparity);

}  // namespace stereowalk::io
