// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/sparsification_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::eval {

namespace {

constexpr int kPanelWidth = 320, kPanelHeight = 250;
constexpr int kLeft = 52, kRight = 14, kTop = 30, kBottom = 44;

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225);
const cv::Scalar kEngine(180, 90, 20);   // BGR: blue
const cv::Scalar kOracle(40, 40, 200);   // red
const cv::Scalar kMarker(0, 140, 255);   // orange

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.4,
          const cv::Scalar& colour = kBlack) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

void dashed(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, double& phase) {
  constexpr double kDash = 7.0, kGap = 5.0;
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  double t = 0.0;
  while (t < length) {
    const double period = std::fmod(phase, kDash + kGap);
    const double left_in_part = period < kDash ? kDash - period : kDash + kGap - period;
    const double step = std::min(length - t, left_in_part);
    if (period < kDash) {
      const cv::Point2d p = a + (b - a) * (t / length), q = a + (b - a) * ((t + step) / length);
      cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)),
               colour, 2, cv::LINE_AA);
    }
    t += step;
    phase += step;
  }
}

// A y-axis top that is a round number of percent, with its tick spacing.
void y_axis(double peak, double& top, double& tick) {
  const double pct = std::max(peak * 100.0, 0.5) * 1.05;
  const double steps[] = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 25, 50};
  tick = 50;
  for (double s : steps)
    if (pct / s <= 5.0) {
      tick = s;
      break;
    }
  top = std::ceil(pct / tick - 1e-9) * tick / 100.0;
  tick /= 100.0;
}

void draw_panel(cv::Mat& img, cv::Point corner, const SparsificationPanel& p) {
  const int plot_w = kPanelWidth - kLeft - kRight, plot_h = kPanelHeight - kTop - kBottom;
  const cv::Point origin(corner.x + kLeft, corner.y + kTop + plot_h);
  double peak = 0.0;
  for (const auto* v : {&p.curve, &p.oracle})
    for (double y : *v)
      if (std::isfinite(y)) peak = std::max(peak, y);
  if (std::isfinite(p.marker_y) && p.marker_x <= 1.0) peak = std::max(peak, p.marker_y);
  double top = 0.0, tick = 0.0;
  y_axis(peak, top, tick);
  const auto at = [&](double x, double y) {
    return cv::Point2d(origin.x + x * plot_w, origin.y - y / top * plot_h);
  };
  text(img, p.title, {corner.x + kLeft, corner.y + 20}, 0.5);
  for (int k = 0; k <= 5; ++k) {  // x: 0, 0.2, ..., 1
    const int x = origin.x + plot_w * k / 5;
    cv::line(img, {x, origin.y - plot_h}, {x, origin.y}, kGrid);
    cv::line(img, {x, origin.y}, {x, origin.y + 4}, kBlack);
    char label[16];
    std::snprintf(label, sizeof label, "%.1f", k / 5.0);
    text(img, label, {x - 9, origin.y + 17}, 0.35);
  }
  for (int k = 0; k * tick <= top + 1e-12; ++k) {
    const int y = cvRound(at(0, k * tick).y);
    cv::line(img, {origin.x, y}, {origin.x + plot_w, y}, kGrid);
    cv::line(img, {origin.x - 4, y}, {origin.x, y}, kBlack);
    char label[16];
    std::snprintf(label, sizeof label, tick < 0.01 ? "%.1f" : "%.0f", 100.0 * k * tick);
    int baseline = 0;
    const int w = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.35, 1, &baseline).width;
    text(img, label, {origin.x - 7 - w, y + 4}, 0.35);  // right-aligned to the axis
  }
  cv::rectangle(img, {origin.x, origin.y - plot_h}, {origin.x + plot_w, origin.y}, kBlack, 1);
  text(img, "fraction of pixels kept", {origin.x + plot_w / 2 - 70, origin.y + 35});
  // y label, written sideways
  cv::Mat label(18, 90, CV_8UC3, cv::Scalar(255, 255, 255));
  text(label, "bad-1 [%]", {4, 13});
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  label.copyTo(img(cv::Rect(corner.x + 2, origin.y - plot_h / 2 - 45, label.cols, label.rows)));

  const auto draw = [&](const std::vector<double>& ys, const cv::Scalar& colour, bool dash) {
    double phase = 0.0;
    for (std::size_t i = 0; i + 1 < ys.size() && i + 1 < p.fraction.size(); ++i) {
      if (!std::isfinite(ys[i]) || !std::isfinite(ys[i + 1])) continue;
      const cv::Point2d a = at(p.fraction[i], ys[i]), b = at(p.fraction[i + 1], ys[i + 1]);
      if (dash)
        dashed(img, a, b, colour, phase);
      else
        cv::line(img, cv::Point(cvRound(a.x), cvRound(a.y)), cv::Point(cvRound(b.x), cvRound(b.y)),
                 colour, 2, cv::LINE_AA);
    }
  };
  draw(p.oracle, kOracle, true);
  draw(p.curve, kEngine, false);
  if (std::isfinite(p.marker_x) && std::isfinite(p.marker_y) && p.marker_x <= 1.0) {
    const cv::Point2d m = at(p.marker_x, p.marker_y);
    cv::drawMarker(img, cv::Point(cvRound(m.x), cvRound(m.y)), kMarker, cv::MARKER_TILTED_CROSS,
                   11, 2, cv::LINE_AA);
  }
}

}  // namespace

void write_sparsification_png(const std::filesystem::path& path, const std::string& title,
                              const std::vector<SparsificationPanel>& panels,
                              const std::string& marker_label, int columns) {
  const int n = static_cast<int>(panels.size());
  columns = std::max(1, std::min(columns, n));
  const int rows = std::max(1, (n + columns - 1) / columns);
  const int width = columns * kPanelWidth;
  // Legend items left to right, wrapped to the figure's width: a sample (0 solid, 1 dashed,
  // 2 marker) and its label.
  const std::pair<int, std::string> items[] = {
      {0, "engine: its pixels ranked by confidence (VALID, then reliability)"},
      {1, "oracle: the same pixels ranked by true error"},
      {2, marker_label}};
  struct Placed {
    int kind;
    const std::string* label;
    cv::Point at;
  };
  std::vector<Placed> placed;
  int x = 12, y = 48;
  for (const auto& [kind, label] : items) {
    if (label.empty()) continue;
    int baseline = 0;
    const int w = 38 + cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline).width;
    if (x > 12 && x + w > width - 12) {
      x = 12;
      y += 20;
    }
    placed.push_back({kind, &label, {x, y}});
    x += w + 28;
  }
  const int header = y + 14;
  cv::Mat img(header + rows * kPanelHeight, width, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title, {12, 22}, 0.55);
  for (const Placed& p : placed) {
    const cv::Point a(p.at.x, p.at.y - 4), b(p.at.x + 30, p.at.y - 4);
    if (p.kind == 0) cv::line(img, a, b, kEngine, 2, cv::LINE_AA);
    if (p.kind == 1) {
      double phase = 0.0;
      dashed(img, a, b, kOracle, phase);
    }
    if (p.kind == 2)
      cv::drawMarker(img, {a.x + 15, a.y}, kMarker, cv::MARKER_TILTED_CROSS, 11, 2, cv::LINE_AA);
    text(img, *p.label, {p.at.x + 38, p.at.y});
  }
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int c = static_cast<int>(i) % columns, r = static_cast<int>(i) / columns;
    draw_panel(img, {c * kPanelWidth, header + r * kPanelHeight}, panels[i]);
  }
  // imwrite picks the encoder from the extension: force PNG whatever the temporary name is.
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", img, bytes)) throw io::IoError(path, "PNG encoding failed");
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw io::IoError(path, "cannot open for writing");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw io::IoError(path, "write failed");
}

}  // namespace stereowalk::eval
