// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/histogram_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::eval {

namespace {

constexpr int kPanelWidth = 420, kPanelHeight = 320;
constexpr int kLeft = 55, kRight = 15, kTop = 40, kBottom = 50;

std::vector<double> fractions(const HistogramPanel& p, const std::vector<double>& values) {
  std::vector<double> f(static_cast<std::size_t>(p.bins), 0.0);
  for (double v : values) {
    const double t = (v - p.lo) / (p.hi - p.lo);
    const int i = std::clamp(static_cast<int>(std::floor(t * p.bins)), 0, p.bins - 1);
    f[static_cast<std::size_t>(i)] += 1.0;
  }
  if (!values.empty())
    for (double& x : f) x /= static_cast<double>(values.size());
  return f;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.4) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

void draw_panel(cv::Mat& img, int x0, const HistogramPanel& p) {
  const int plot_w = kPanelWidth - kLeft - kRight, plot_h = kPanelHeight - kTop - kBottom;
  const cv::Point origin(x0 + kLeft, kTop + plot_h);
  std::vector<std::vector<double>> all;
  double peak = 0.0;
  for (const auto& s : p.series) {
    all.push_back(fractions(p, s.values));
    peak = std::max(peak, *std::max_element(all.back().begin(), all.back().end()));
  }
  peak = peak > 0 ? peak * 1.1 : 1.0;
  text(img, p.title, {x0 + kLeft, 22}, 0.5);
  cv::rectangle(img, {origin.x, kTop}, {origin.x + plot_w, origin.y}, cv::Scalar(0, 0, 0), 1);
  // x ticks
  const int first = static_cast<int>(std::ceil(p.lo / p.tick - 1e-9));
  const int last = static_cast<int>(std::floor(p.hi / p.tick + 1e-9));
  for (int k = first; k <= last; ++k) {
    const double v = k * p.tick;
    const int x = origin.x + static_cast<int>(std::lround((v - p.lo) / (p.hi - p.lo) * plot_w));
    cv::line(img, {x, origin.y}, {x, origin.y + 4}, cv::Scalar(0, 0, 0));
    char label[32];
    std::snprintf(label, sizeof label, "%g", v * p.label_scale);
    text(img, label, {x - 8, origin.y + 18}, 0.35);
  }
  text(img, p.x_label, {origin.x + plot_w / 2 - 70, origin.y + 38});
  // y ticks: fraction of pixels
  for (int k = 0; k <= 4; ++k) {
    const double v = peak * k / 4.0;
    const int y = origin.y - static_cast<int>(std::lround(v / peak * plot_h));
    cv::line(img, {origin.x - 4, y}, {origin.x, y}, cv::Scalar(0, 0, 0));
    char label[32];
    std::snprintf(label, sizeof label, "%.2f", v);
    text(img, label, {x0 + 8, y + 4}, 0.35);
  }
  const double bin_w = static_cast<double>(plot_w) / p.bins;
  for (std::size_t s = 0; s < p.series.size(); ++s) {
    const cv::Scalar colour(p.series[s].b, p.series[s].g, p.series[s].r);
    for (int i = 0; i < p.bins; ++i) {
      const double f = all[s][static_cast<std::size_t>(i)];
      if (f <= 0) continue;
      const int xa = origin.x + static_cast<int>(std::lround(i * bin_w));
      const int xb = origin.x + static_cast<int>(std::lround((i + 1) * bin_w));
      const int y = origin.y - static_cast<int>(std::lround(f / peak * plot_h));
      if (s == 0)
        cv::rectangle(img, {xa, y}, {xb, origin.y}, colour, cv::FILLED);
      else
        cv::rectangle(img, {xa, y}, {xb, origin.y}, colour, 1);
    }
    const int ly = kTop + 14 + 16 * static_cast<int>(s);
    cv::rectangle(img, {origin.x + 8, ly - 9}, {origin.x + 20, ly}, colour,
                  s == 0 ? cv::FILLED : 1);
    text(img, p.series[s].label, {origin.x + 26, ly}, 0.38);
  }
}

}  // namespace

void write_histogram_png(const std::filesystem::path& path,
                         const std::vector<HistogramPanel>& panels) {
  cv::Mat img(kPanelHeight, kPanelWidth * static_cast<int>(std::max<std::size_t>(1, panels.size())),
              CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(img, static_cast<int>(i) * kPanelWidth, panels[i]);
  // imwrite picks the encoder from the extension: force PNG whatever the temporary name is.
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", img, bytes)) throw io::IoError(path, "PNG encoding failed");
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw io::IoError(path, "cannot open for writing");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw io::IoError(path, "write failed");
}

}  // namespace stereowalk::eval
