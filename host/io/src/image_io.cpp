// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/io/image_io.hpp"

#include <cmath>
#include <cstring>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::io {

namespace {

cv::Mat read_any(const std::filesystem::path& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path, "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "not a regular file");
  cv::Mat m;
  try {
    m = cv::imread(path.string(), flags);
  } catch (const cv::Exception& e) {
    throw IoError(path, std::string("cannot decode image: ") + e.what());
  }
  if (m.empty()) throw IoError(path, "cannot decode image (not a PNG, PGM, PPM or JPEG file?)");
  return m;
}

void write_mat(const std::filesystem::path& path, const cv::Mat& m) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), m);
  } catch (const cv::Exception& e) {
    throw IoError(path, std::string("cannot write image: ") + e.what());
  }
  if (!ok) throw IoError(path, "cannot write image");
}

}  // namespace

Plane<std::uint8_t> read_luma(const std::filesystem::path& path) {
  cv::Mat m = read_any(path, cv::IMREAD_UNCHANGED);
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw IoError(path, "unsupported pixel depth (need 8 or 16 bit)");
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  else if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2GRAY);
  else if (m.channels() != 1) throw IoError(path, "unsupported number of channels");
  Plane<std::uint8_t> out(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) std::memcpy(out.row(y), m.ptr<std::uint8_t>(y), out.width());
  return out;
}

Plane<std::uint16_t> read_gray16(const std::filesystem::path& path) {
  cv::Mat m = read_any(path, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  if (m.channels() != 1) throw IoError(path, "expected a gray image");
  m.convertTo(m, CV_16U);
  Plane<std::uint16_t> out(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y)
    std::memcpy(out.row(y), m.ptr<std::uint16_t>(y), sizeof(std::uint16_t) * out.width());
  return out;
}

void write_png(const std::filesystem::path& path, const Plane<std::uint8_t>& image) {
  const cv::Mat m(image.height(), image.width(), CV_8UC1, const_cast<std::uint8_t*>(image.data()));
  write_mat(path, m);
}

void write_png(const std::filesystem::path& path, const Plane<Rgb>& image) {
  cv::Mat m(image.height(), image.width(), CV_8UC3);
  for (int y = 0; y < image.height(); ++y) {
    auto* dst = m.ptr<std::uint8_t>(y);
    const Rgb* src = image.row(y);
    for (int x = 0; x < image.width(); ++x) {
      dst[3 * x + 0] = src[x].b;
      dst[3 * x + 1] = src[x].g;
      dst[3 * x + 2] = src[x].r;
    }
  }
  write_mat(path, m);
}

Plane<Rgb> colorize_disparity(const Plane<float>& disparity, float max_disparity) {
  cv::Mat gray(disparity.height(), disparity.width(), CV_8UC1);
  const float scale = max_disparity > 0.0f ? 255.0f / max_disparity : 0.0f;
  for (int y = 0; y < disparity.height(); ++y)
    for (int x = 0; x < disparity.width(); ++x) {
      const float d = disparity.at(x, y);
      gray.at<std::uint8_t>(y, x) =
          std::isfinite(d) ? cv::saturate_cast<std::uint8_t>(d * scale) : std::uint8_t{0};
    }
  cv::Mat color;
  cv::applyColorMap(gray, color, cv::COLORMAP_JET);
  Plane<Rgb> out(disparity.width(), disparity.height());
  for (int y = 0; y < disparity.height(); ++y)
    for (int x = 0; x < disparity.width(); ++x) {
      const bool valid = std::isfinite(disparity.at(x, y));
      const auto bgr = color.at<cv::Vec3b>(y, x);
      out.at(x, y) = valid ? Rgb{bgr[2], bgr[1], bgr[0]} : Rgb{0, 0, 0};
    }
  return out;
}

}  // namespace stereowalk::io
