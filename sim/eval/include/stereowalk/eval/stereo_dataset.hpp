// SPDX-License-Identifier: Apache-2.0
// A folder of stereo scenes with ground truth, as `stereowalk evaluate --dataset` reads it:
//
//   DIR/dataset.yaml          scale: 3                  (8/16-bit truth: disparity = value / scale)
//                             scenes: {tsukuba: {scale: 16}}   (optional, per-scene overrides)
//   DIR/SCENE/left.png|ppm, right.png|ppm, gt.png|pgm|pfm (PFM: disparity as is, non-finite =
//             unknown; 8/16-bit: 0 = unknown), nonocc.png (non-zero = scored)
//
// dataset.yaml is OpenCV FileStorage YAML (as the world files); a file without the `%YAML:1.0`
// line is read as if it had one. Every folder of DIR not starting with '.' is a scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "stereowalk/hls/plane.hpp"

namespace stereowalk::eval {

struct StereoSceneFiles {
  std::string name;
  std::filesystem::path left, right, truth, mask;
  double truth_scale = 0.0;  // for an 8/16-bit truth; 0 for a PFM
};

// The scenes sorted by name. Throws io::IoError naming the file and the problem: DIR or
// dataset.yaml missing, a YAML error (with its line), an unknown key, a scale that is not a
// positive number, an override for a folder that is not there, a scene without one of its files,
// an 8/16-bit truth without a scale, no scene at all. Reads no image.
std::vector<StereoSceneFiles> read_stereo_dataset(const std::filesystem::path& dir);

struct StereoScene {
  Plane<std::uint8_t> left, right;  // luma
  Plane<float> truth;               // px, +inf = unknown
  Plane<std::uint8_t> mask;         // 255 = scored, 0 = not
};

// Decodes one scene's files. Throws io::IoError naming the file that cannot be decoded or whose
// size differs from the left image's.
StereoScene load_stereo_scene(const StereoSceneFiles& files);

// Ground truth: a PFM as is; an 8/16-bit image divided by scale (0 = unknown, +inf).
Plane<float> load_truth(const std::filesystem::path& path, double scale);
// A mask image (8 or 16 bit): 255 where non-zero.
Plane<std::uint8_t> load_mask(const std::filesystem::path& path);

}  // namespace stereowalk::eval
