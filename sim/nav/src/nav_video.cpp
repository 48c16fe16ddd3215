// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/nav/nav_video.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "stereowalk/io/io_error.hpp"
#include "stereowalk/mapping/map_files.hpp"

namespace stereowalk::nav {

namespace {
constexpr int kCaptionHeight = 24;
}

struct NavVideo::Writer {
  cv::VideoWriter video;
  cv::Mat canvas;  // the whole frame, reused
  cv::Mat grey;    // a disparity scaled to 8 bits
};

NavVideo::NavVideo(const std::filesystem::path& path, double fps, int width, int height,
                   double max_disparity)
    : writer_(std::make_unique<Writer>()),
      path_(path),
      width_(width),
      height_(height),
      max_disparity_(max_disparity) {
  if (!(fps > 0 && fps <= 1000) || width < 16 || height < 16 || !(max_disparity > 0))
    throw std::invalid_argument("nav video: fps, sizes and max_disparity must be positive");
  const cv::Size size(2 * width + height, height + kCaptionHeight);
  // OpenCV's built-in Motion-JPEG AVI writer: the same file on every machine.
  writer_->video.open(path.string(), cv::CAP_OPENCV_MJPEG,
                      cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size);
  if (!writer_->video.isOpened()) throw io::IoError(path, "cannot open for writing a video");
  // Quality 50: the panels are camera noise and false colour, which JPEG finds expensive (the
  // writer takes it through set(), not through open()'s parameters).
  writer_->video.set(cv::VIDEOWRITER_PROP_QUALITY, 50);
  writer_->canvas.create(size, CV_8UC3);
}

NavVideo::~NavVideo() { close(); }

void NavVideo::close() {
  if (writer_ && writer_->video.isOpened()) writer_->video.release();
}

void NavVideo::add(const VideoFrameContent& f) {
  if (!f.left || !f.disparity || !f.map)
    throw std::invalid_argument("nav video: a frame needs the image, the disparity and the map");
  if (f.left->width() != width_ || f.left->height() != height_ ||
      f.disparity->width() != width_ || f.disparity->height() != height_)
    throw std::invalid_argument("nav video: image or disparity not " + std::to_string(width_) +
                                "x" + std::to_string(height_));
  if (!writer_->video.isOpened()) throw io::IoError(path_, "the video is closed");
  cv::Mat& canvas = writer_->canvas;
  canvas.setTo(cv::Scalar(0, 0, 0));

  // The camera image.
  // (OpenCV's Mat header wants a non-const pointer; nothing writes through it.)
  const cv::Mat left(height_, width_, CV_8UC1, const_cast<std::uint8_t*>(f.left->data()));
  cv::cvtColor(left, canvas(cv::Rect(0, 0, width_, height_)), cv::COLOR_GRAY2BGR);

  // The disparity, colour-coded; no match black.
  writer_->grey.create(height_, width_, CV_8UC1);
  cv::Mat invalid(height_, width_, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < height_; ++y) {
    auto* g = writer_->grey.ptr<std::uint8_t>(y);
    auto* bad = invalid.ptr<std::uint8_t>(y);
    for (int x = 0; x < width_; ++x) {
      const float d = f.disparity->at(x, y);
      if (!std::isfinite(d)) {
        g[x] = 0;
        bad[x] = 255;
      } else {
        g[x] = static_cast<std::uint8_t>(
            std::clamp(255.0 * d / max_disparity_, 0.0, 255.0) + 0.5);
      }
    }
  }
  cv::Mat colour;
  cv::applyColorMap(writer_->grey, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(0, 0, 0), invalid);
  colour.copyTo(canvas(cv::Rect(width_, 0, width_, height_)));

  // The grid, scaled to the panel.
  mapping::GridPngOptions png;
  png.pixels_per_cell = std::max(1, height_ / std::max(f.map->width, f.map->height) + 1);
  png.path = f.plan;
  png.robot = mapping::RobotPose2d{f.robot.head<2>(), f.robot.z()};
  const Plane<io::Rgb> grid = mapping::render_grid(*f.map, png);
  static_assert(sizeof(io::Rgb) == 3);
  const cv::Mat rgb(grid.height(), grid.width(), CV_8UC3, const_cast<io::Rgb*>(grid.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::resize(bgr, canvas(cv::Rect(2 * width_, 0, height_, height_)), cv::Size(height_, height_),
             0, 0, cv::INTER_NEAREST);

  cv::putText(canvas, f.caption, cv::Point(6, height_ + kCaptionHeight - 7),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
  writer_->video.write(canvas);
  ++frames_;
}

}  // namespace stereowalk::nav
