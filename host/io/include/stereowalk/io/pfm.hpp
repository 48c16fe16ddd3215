// SPDX-License-Identifier: Apache-2.0
// Middlebury PFM: "Pf" header, width height, scale (negative = little endian), float32 rows
// stored bottom to top. +inf marks an invalid pixel.
#pragma once

#include <filesystem>

#include "stereowalk/hls/plane.hpp"

namespace stereowalk::io {

Plane<float> read_pfm(const std::filesystem::path& path);
void write_pfm(const std::filesystem::path& path, const Plane<float>& image);

}  // namespace stereowalk::io
