// SPDX-License-Identifier: Apache-2.0
// Named test scenes and random scenes. All of them are meant to be seen from make_head_rig()
// with its defaults (0.45 m high, 30 degrees down), where floor disparities stay in 0..63 px.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "stereowalk/scene/world.hpp"

namespace stereowalk::scene {

// default: like the paper's figure 4: carpet floor, a white sheet of paper in the lower left,
//          a striped panel, three textured boxes at 0.6..2 m and a textured back wall at 2.5 m.
// carpet:  the carpet floor alone.
// sheet:   a big white sheet covering most of the floor in view.
// stripes: a striped panel across the view (see make_stripes_scene).
// Throws std::invalid_argument, listing the known names, for any other name.
World make_scene(std::string_view name);
std::span<const std::string_view> scene_names();

// A vertical striped panel facing the camera across the whole view, its front face at
// `distance` metres ahead of the camera, on the carpet floor. From the default head, 0.04 m
// stripes at 0.7 m appear with a period of about 10 px (panel bottom) to 14 px (image top).
World make_stripes_scene(double period = 0.04, double distance = 0.7);

// Random boxes, textures and decals in view 0.4..2.5 m ahead, always on a textured floor.
World make_random_scene(std::uint64_t seed);

}  // namespace stereowalk::scene
