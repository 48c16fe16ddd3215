// Time per 352x288 frame at 64 disparities: the bit-accurate model (1 and all threads) beside
// OpenCV's StereoBM (same window) on the same rendered images.
// Run: build/release/bench/bench_stereo
#include <benchmark/benchmark.h>

#include "stereowalk/eval/opencv_baselines.hpp"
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
                                      {0, 64, stereowalk::hls::kDefaultWindow});
  for (auto _ : state) bm.compute(f.left, f.right);
  state.SetItemsProcessed(state.iterations() * f.left.width() * f.left.height() * 64);
}
BENCHMARK(BM_OpenCvStereoBM)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ModelDirect(benchmark::State& state) {
  const auto& f = frame();
  const auto params = stereowalk::hls::EngineParams::defaults();
  for (auto _ : state) {
    auto out = stereowalk::hls::compute_disparity_direct(f.left, f.right, params);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ModelDirect)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
