// SPDX-License-Identifier: Apache-2.0
// Time per 352x288 frame at 64 disparities: the bit-accurate model (1 and all threads) beside
// OpenCV's StereoBM (same window) on the same rendered images; the model's rectifier (one
// camera's image through a grid) beside OpenCV's bilinear remap with full float maps.
// Run: build/release/bench/bench_stereo
#include <benchmark/benchmark.h>

#include "stereowalk/eval/opencv_baselines.hpp"
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace {

const stereowalk::scene::RenderedPair& frame() {
  static const stereowalk::scene::RenderedPair pair = [] {
    const auto world = stereowalk::scene::make_scene("default");
    return stereowalk::scene::render(world, stereowalk::scene::make_head_rig(), {}, 1);
  }();
  return pair;
}

void BM_Model(benchmark::State& state) {
  const auto& f = frame();
  const auto params = stereowalk::hls::EngineParams::defaults();
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto out = stereowalk::hls::compute_disparity(f.left, f.right, params,
                                                  stereowalk::hls::kDefaultWindow, threads);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations() * f.left.width() * f.left.height() * 64);
  state.SetLabel("pixel-disparities/s");
}
BENCHMARK(BM_Model)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvStereoBM(benchmark::State& state) {
  const auto& f = frame();
  stereowalk::eval::StereoBmRunner bm(f.left.width(), f.left.height(),
                                      {0, 64, 7});  // block 7: what the engine is compared with
  for (auto _ : state) bm.compute(f.left, f.right);
  state.SetItemsProcessed(state.iterations() * f.left.width() * f.left.height() * 64);
}
BENCHMARK(BM_OpenCvStereoBM)->Unit(benchmark::kMillisecond)->UseRealTime();

// The golden twin sums every window from scratch (81 Hamming distances of two freshly computed
// census codes per pixel and level): on a 96x48 crop, or it would take minutes.
void BM_ModelDirect(benchmark::State& state) {
  const auto& f = frame();
  stereowalk::Plane<std::uint8_t> left(96, 48), right(96, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 96; ++x) {
      left.at(x, y) = f.left.at(x + 128, y + 120);
      right.at(x, y) = f.right.at(x + 128, y + 120);
    }
  const auto params = stereowalk::hls::EngineParams::defaults();
  for (auto _ : state) {
    auto out = stereowalk::hls::compute_disparity_direct(left, right, params);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ModelDirect)->Unit(benchmark::kMillisecond)->Iterations(1);

// A barrel-like grid (sources up to 5 px away) and its exact float maps, for both.
stereowalk::hls::RectifyGrid bent_grid(int w, int h) {
  auto g = stereowalk::hls::RectifyGrid::identity(w, h);
  for (int gy = 0; gy < g.rows; ++gy)
    for (int gx = 0; gx < g.columns; ++gx) {
      const double x = gx * 16.0, y = gy * 16.0;
      const double nx = (x - w / 2.0) / (w / 2.0), ny = (y - h / 2.0) / (h / 2.0);
      const double r2 = nx * nx + ny * ny;
      const auto n = static_cast<std::size_t>(gy * g.columns + gx);
      g.source_x[n] = static_cast<std::int16_t>(std::lround((x - 4 * nx * r2) * 64));
      g.source_y[n] = static_cast<std::int16_t>(std::lround((y - 4 * ny * r2) * 64));
    }
  return g;
}

void BM_Rectify(benchmark::State& state) {
  const auto& f = frame();
  const auto grid = bent_grid(f.left.width(), f.left.height());
  for (auto _ : state) {
    auto out = stereowalk::hls::rectify(f.left, grid);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations() * f.left.width() * f.left.height());
}
BENCHMARK(BM_Rectify)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvRemap(benchmark::State& state) {
  const auto& f = frame();
  const int w = f.left.width(), h = f.left.height();
  const auto grid = bent_grid(w, h);
  cv::Mat map_x(h, w, CV_32FC1), map_y(h, w, CV_32FC1), out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto s = stereowalk::hls::rect_source_point(grid, x, y);
      map_x.at<float>(y, x) = static_cast<float>(s.x / 64.0);
      map_y.at<float>(y, x) = static_cast<float>(s.y / 64.0);
    }
  const cv::Mat in(h, w, CV_8UC1, const_cast<std::uint8_t*>(f.left.data()));
  for (auto _ : state) {
    cv::remap(in, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetItemsProcessed(state.iterations() * w * h);
}
BENCHMARK(BM_OpenCvRemap)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
