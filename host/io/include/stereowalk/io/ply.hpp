// SPDX-License-Identifier: Apache-2.0
// Point clouds as PLY (binary little-endian: float x, y, z and uchar red, green, blue per
// vertex), which MeshLab, Open3D and CloudCompare open.
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <vector>

#include "stereowalk/io/image_io.hpp"

namespace stereowalk::io {

struct PlyPoint {
  std::array<float, 3> position;  // metres
  Rgb colour;
};

// Throws IoError naming the file when it cannot be written.
void write_ply(const std::filesystem::path& path, std::span<const PlyPoint> points);

// The points of a PLY file as write_ply writes it (and ASCII PLY with the same properties):
// for tests and round trips. Throws IoError naming the file and the problem.
std::vector<PlyPoint> read_ply(const std::filesystem::path& path);

}  // namespace stereowalk::io
