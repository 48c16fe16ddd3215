// SPDX-License-Identifier: Apache-2.0
// Histograms drawn as a PNG, in the manner of the paper's figure 7 (distribution of the distance
// of floor pixels from the plane): one panel per data set, each with one or more series as
// outlined bars, a legend and labelled axes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stereowalk::eval {

struct HistogramSeries {
  std::string label;
  std::vector<double> values;  // samples; those outside the panel's range count in the end bins
  unsigned char r = 0, g = 0, b = 0;
};

struct HistogramPanel {
  std::string title;
  double lo = -0.05, hi = 0.05;  // range of the x axis (the samples' unit)
  int bins = 50;
  double tick = 0.01;            // x-axis labels every `tick`
  double label_scale = 1000.0;   // labels show value * scale (metres -> mm)
  std::string x_label = "distance from plane [mm]";
  std::vector<HistogramSeries> series;
};

// Fractions (not counts) on the y axis, so that series of different sizes compare. Panels
// side by side. Throws io::IoError when the file cannot be written.
void write_histogram_png(const std::filesystem::path& path,
                         const std::vector<HistogramPanel>& panels);

}  // namespace stereowalk::eval
