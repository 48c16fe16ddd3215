// SPDX-License-Identifier: Apache-2.0
// The host's BT.656 decoder on one 352x288 disparity frame (the mode-2 test pattern: every pixel
// word carries payload), pushed as one span (runs of pixel words decoded at once) and a byte at
// a time (every byte through the full checks).
// Run: build/release/bench/bench_video
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "stereowalk/video/bt656.hpp"

namespace {

namespace video = stereowalk::video;

const std::vector<std::uint8_t>& stream() {
  static const std::vector<std::uint8_t> bytes = [] {
    video::FrameHeader h;
    h.mode = 2;
    return video::encode_frame(h, stereowalk::hls::DisparityFrame{});
  }();
  return bytes;
}

void BM_DecodeFrameAsSpan(benchmark::State& state) {
  video::Bt656Decoder d;
  for (auto _ : state) {
    d.push(stream());
    benchmark::DoNotOptimize(d.next_frame());
  }
  state.counters["bytes"] = static_cast<double>(stream().size());
}
BENCHMARK(BM_DecodeFrameAsSpan)->Unit(benchmark::kMillisecond);

void BM_DecodeFrameByteAtATime(benchmark::State& state) {
  video::Bt656Decoder d;
  for (auto _ : state) {
    for (const std::uint8_t b : stream()) d.push(b);
    benchmark::DoNotOptimize(d.next_frame());
  }
}
BENCHMARK(BM_DecodeFrameByteAtATime)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
