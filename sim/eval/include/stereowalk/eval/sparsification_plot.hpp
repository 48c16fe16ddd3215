// SPDX-License-Identifier: Apache-2.0
// Sparsification curves drawn as a PNG (OpenCV drawing, as the histogram plot): one panel per
// scene in a grid, each with the engine's curve (solid), the oracle's (dashed) and optionally
// one marked point (StereoBM's bad-1 at its density), labelled axes and a legend above the grid.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace stereowalk::eval {

struct SparsificationPanel {
  std::string title;
  std::vector<double> fraction;  // x: fraction of the engine's pixels kept, (0, 1]
  std::vector<double> curve;     // y: bad-1 (a fraction) by the engine's confidence
  std::vector<double> oracle;    // y: bad-1 by true error
  // A point to mark (x, y as above); not drawn when NaN or x > 1.
  double marker_x = std::numeric_limits<double>::quiet_NaN();
  double marker_y = std::numeric_limits<double>::quiet_NaN();
};

// `title` goes above the legend; `marker_label` names the marked points in the legend.
// Throws io::IoError when the file cannot be written.
void write_sparsification_png(const std::filesystem::path& path, const std::string& title,
                              const std::vector<SparsificationPanel>& panels,
                              const std::string& marker_label, int columns = 4);

}  // namespace stereowalk::eval
