// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/opencv_baselines.hpp"

#include <cstring>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace stereowalk::eval {

namespace {

cv::Mat as_mat(const Plane<std::uint8_t>& p) {
  return cv::Mat(p.height(), p.width(), CV_8UC1, const_cast<std::uint8_t*>(p.data()));
}

int round_up16(int n) { return (n + 15) / 16 * 16; }

Plane<float> from_fixed16(const cv::Mat& disp, int min_disparity) {
  Plane<float> out(disp.cols, disp.rows, std::numeric_limits<float>::infinity());
  // OpenCV marks invalid pixels with (min_disparity - 1) * 16.
  const int invalid = (min_disparity - 1) * 16;
  for (int y = 0; y < disp.rows; ++y) {
    const auto* row = disp.ptr<std::int16_t>(y);
    for (int x = 0; x < disp.cols; ++x)
      if (row[x] > invalid) out.at(x, y) = static_cast<float>(row[x]) / 16.0f;
  }
  return out;
}

}  // namespace

struct StereoBmRunner::Impl {
  cv::Ptr<cv::StereoBM> bm;
  cv::Mat disp;
  int min_disparity = 0;
};

StereoBmRunner::StereoBmRunner(int width, int height, const BaselineOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->bm = cv::StereoBM::create(round_up16(options.num_disparities), options.block_size);
  impl_->bm->setMinDisparity(options.min_disparity);
  impl_->disp.create(height, width, CV_16S);
  impl_->min_disparity = options.min_disparity;
}

StereoBmRunner::~StereoBmRunner() = default;

void StereoBmRunner::compute(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right) {
  impl_->bm->compute(as_mat(left), as_mat(right), impl_->disp);
}

Plane<float> StereoBmRunner::result() const {
  return from_fixed16(impl_->disp, impl_->min_disparity);
}

Plane<float> stereo_bm(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                       const BaselineOptions& options) {
  StereoBmRunner runner(left.width(), left.height(), options);
  runner.compute(left, right);
  return runner.result();
}

Plane<float> stereo_sgbm(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                         const BaselineOptions& options) {
  const int block = options.block_size;
  // P1/P2 as OpenCV's stereo_match sample sets them for one channel.
  auto sgbm = cv::StereoSGBM::create(options.min_disparity, round_up16(options.num_disparities),
                                     block, 8 * block * block, 32 * block * block, 1, 63, 10, 100,
                                     32, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disp;
  sgbm->compute(as_mat(left), as_mat(right), disp);
  return from_fixed16(disp, options.min_disparity);
}

}  // namespace stereowalk::eval
