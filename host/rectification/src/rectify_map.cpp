// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/rectification/rectify_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::rectification {

namespace {

constexpr char kMagic[8] = {'S', 'W', 'R', 'E', 'C', 'T', '0', '1'};
constexpr std::size_t kHeaderBytes = sizeof kMagic + 2 + 2 + 1 + 1;

void check_calibration(const geometry::StereoCalibration& c) {
  const auto finite = [](const geometry::LensIntrinsics& l) {
    return std::isfinite(l.fx) && std::isfinite(l.fy) && std::isfinite(l.cx) &&
           std::isfinite(l.cy) &&
           std::all_of(l.distortion.begin(), l.distortion.end(),
                       [](double v) { return std::isfinite(v); });
  };
  if (!finite(c.left) || !finite(c.right) || !c.rect_left.allFinite() ||
      !c.rect_right.allFinite() || !c.proj_left.allFinite() || !c.proj_right.allFinite())
    throw std::invalid_argument("rectification::fit_grid: a calibration value is not finite");
  if (std::abs(c.proj_left.leftCols<3>().determinant()) < 1e-12 ||
      std::abs(c.proj_right.leftCols<3>().determinant()) < 1e-12)
    throw std::invalid_argument("rectification::fit_grid: a rectified projection is singular");
}

std::int16_t to_node(double coordinate_px, int& saturated) {
  const double q = std::round(coordinate_px * hls::kRectCoordOne);
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  if (q < lo || q > hi) ++saturated;
  return static_cast<std::int16_t>(std::clamp(q, lo, hi));
}

void put_u16(std::string& out, unsigned v) {
  out.push_back(static_cast<char>(v & 0xffu));
  out.push_back(static_cast<char>((v >> 8) & 0xffu));
}
void put_i16(std::string& out, std::int16_t v) { put_u16(out, static_cast<std::uint16_t>(v)); }

}  // namespace

GridFit fit_grid(const geometry::StereoCalibration& calibration, geometry::Side side, int width,
                 int height) {
  check_calibration(calibration);
  const bool left = side == geometry::Side::Left;
  const geometry::LensIntrinsics& lens = left ? calibration.left : calibration.right;
  const Eigen::Matrix3d& rotation = left ? calibration.rect_left : calibration.rect_right;
  const Eigen::Matrix3d projection =
      (left ? calibration.proj_left : calibration.proj_right).leftCols<3>();
  GridFit fit;
  fit.grid = hls::RectifyGrid::identity(width, height);
  if (const auto problem = hls::check_grid(fit.grid, width, height))
    throw std::invalid_argument("rectification::fit_grid: " + *problem);
  const int columns = fit.grid.columns, rows = fit.grid.rows;
  const int nodes = columns * rows;

  // OpenCV's full map: the reference the grid is fitted to and measured against.
  const cv::Mat k = (cv::Mat_<double>(3, 3) << lens.fx, 0, lens.cx, 0, lens.fy, lens.cy, 0, 0, 1);
  cv::Mat r(3, 3, CV_64F), p(3, 3, CV_64F), d(1, 5, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      r.at<double>(i, j) = rotation(i, j);
      p.at<double>(i, j) = projection(i, j);
    }
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = lens.distortion[static_cast<std::size_t>(i)];
  cv::Mat map_x, map_y;
  cv::initUndistortRectifyMap(k, d, r, p, cv::Size(width, height), CV_32FC1, map_x, map_y);

  // Least squares over every pixel: the interpolation is linear in the nodes, with the exact
  // weights the hardware uses ((16 - f) / 16 per axis). One normal matrix for both coordinates.
  // Sparse (each pixel couples the 4 nodes of its cell): the normal matrix is banded.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(width) * height * 16);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nodes, 2);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int gx = x >> hls::kRectGridShift, gy = y >> hls::kRectGridShift;
      const double fx = (x & (hls::kRectGridStep - 1)) / double(hls::kRectGridStep);
      const double fy = (y & (hls::kRectGridStep - 1)) / double(hls::kRectGridStep);
      const int index[4] = {gy * columns + gx, gy * columns + gx + 1, (gy + 1) * columns + gx,
                            (gy + 1) * columns + gx + 1};
      const double weight[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
      const double target[2] = {map_x.at<float>(y, x), map_y.at<float>(y, x)};
      for (int a = 0; a < 4; ++a) {
        if (weight[a] == 0.0) continue;
        for (int b = 0; b < 4; ++b) entries.emplace_back(index[a], index[b], weight[a] * weight[b]);
        rhs(index[a], 0) += weight[a] * target[0];
        rhs(index[a], 1) += weight[a] * target[1];
      }
    }
  Eigen::SparseMatrix<double> normal(nodes, nodes);
  normal.setFromTriplets(entries.begin(), entries.end());  // sums the duplicates
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success)
    throw std::invalid_argument("rectification::fit_grid: the grid's normal equations are singular");
  const Eigen::MatrixXd solution = solver.solve(rhs);
  for (int i = 0; i < nodes; ++i) {
    fit.grid.source_x[static_cast<std::size_t>(i)] = to_node(solution(i, 0), fit.saturated_nodes);
    fit.grid.source_y[static_cast<std::size_t>(i)] = to_node(solution(i, 1), fit.saturated_nodes);
  }

  // The error of what the hardware computes, against the full map.
  double sum_sq = 0.0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const hls::SourcePoint s = hls::rect_source_point(fit.grid, x, y);
      const double dx = s.x / double(hls::kRectCoordOne) - map_x.at<float>(y, x);
      const double dy = s.y / double(hls::kRectCoordOne) - map_y.at<float>(y, x);
      const double e2 = dx * dx + dy * dy;
      sum_sq += e2;
      fit.max_error_px = std::max(fit.max_error_px, std::sqrt(e2));
      fit.max_shift_px = std::max(fit.max_shift_px, std::hypot(map_x.at<float>(y, x) - double(x),
                                                               map_y.at<float>(y, x) - double(y)));
    }
  fit.rms_error_px = std::sqrt(sum_sq / (double(width) * height));
  fit.vertical_reach = hls::rect_vertical_reach(fit.grid, width, height);
  return fit;
}

StereoMapFit fit_stereo_map(const geometry::StereoCalibration& calibration, int width,
                            int height) {
  StereoMapFit fit{{}, fit_grid(calibration, geometry::Side::Left, width, height),
                   fit_grid(calibration, geometry::Side::Right, width, height)};
  fit.map = {fit.left.grid, fit.right.grid};
  return fit;
}

std::string map_row_bytes(const hls::StereoRectifyMap& map, int gy) {
  std::string out;
  for (int gx = 0; gx < map.left.columns; ++gx) {
    put_i16(out, map.left.x_at(gx, gy));
    put_i16(out, map.left.y_at(gx, gy));
    put_i16(out, map.right.x_at(gx, gy));
    put_i16(out, map.right.y_at(gx, gy));
  }
  return out;
}

void write_map_file(const std::filesystem::path& path, const hls::StereoRectifyMap& map,
                    int width, int height) {
  for (const hls::RectifyGrid* grid : {&map.left, &map.right})
    if (const auto problem = hls::check_grid(*grid, width, height))
      throw std::invalid_argument("rectification::write_map_file: " + *problem);
  std::string bytes(kMagic, sizeof kMagic);
  put_u16(bytes, static_cast<unsigned>(width));
  put_u16(bytes, static_cast<unsigned>(height));
  bytes.push_back(static_cast<char>(map.left.columns));
  bytes.push_back(static_cast<char>(map.left.rows));
  for (int gy = 0; gy < map.left.rows; ++gy) bytes += map_row_bytes(map, gy);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw io::IoError(path, "cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw io::IoError(path, "write failed");
}

hls::StereoRectifyMap read_map_file(const std::filesystem::path& path, int& width, int& height) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::IoError(path, "cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kHeaderBytes)
    throw io::IoError(path, "too short for a rectification map (" + std::to_string(bytes.size()) +
                                " bytes)");
  if (!std::equal(std::begin(kMagic), std::end(kMagic), bytes.begin()))
    throw io::IoError(path, "not a rectification map (bad magic; expected SWRECT01)");
  const auto byte = [&bytes](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  const auto u16 = [&byte](std::size_t i) { return unsigned{byte(i)} | unsigned{byte(i + 1)} << 8; };
  const int w = static_cast<int>(u16(8)), h = static_cast<int>(u16(10));
  hls::StereoRectifyMap map{hls::RectifyGrid::identity(std::max(w, 2), std::max(h, 2)),
                            hls::RectifyGrid::identity(std::max(w, 2), std::max(h, 2))};
  if (const auto problem = hls::check_grid(map.left, w, h)) throw io::IoError(path, *problem);
  if (byte(12) != map.left.columns || byte(13) != map.left.rows)
    throw io::IoError(path, "grid of " + std::to_string(byte(12)) + "x" +
                                std::to_string(byte(13)) + " nodes, a " + std::to_string(w) + "x" +
                                std::to_string(h) + " image needs " +
                                std::to_string(map.left.columns) + "x" +
                                std::to_string(map.left.rows));
  const std::size_t nodes = map.left.source_x.size();
  const std::size_t expected = kHeaderBytes + nodes * hls::kRectMapNodeBytes;
  if (bytes.size() != expected)
    throw io::IoError(path, std::to_string(bytes.size()) + " bytes, a " + std::to_string(w) + "x" +
                                std::to_string(h) + " map has " + std::to_string(expected));
  const auto i16 = [&u16](std::size_t i) { return static_cast<std::int16_t>(u16(i)); };
  for (std::size_t n = 0; n < nodes; ++n) {
    const std::size_t at = kHeaderBytes + n * hls::kRectMapNodeBytes;
    map.left.source_x[n] = i16(at);
    map.left.source_y[n] = i16(at + 2);
    map.right.source_x[n] = i16(at + 4);
    map.right.source_y[n] = i16(at + 6);
  }
  width = w;
  height = h;
  return map;
}

}  // namespace stereowalk::rectification
