// SPDX-License-Identifier: Apache-2.0
// Runs the fuzz target's harness (fuzz_link.cpp, oracle and all) over the seed corpus with the
// project's compiler, so that CI checks the harness and the corpus without clang:
//   fuzz_link_replay DIR
// valid_* files must have every frame ACKed, nack_* files at least one response and no ACK.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_link.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_link_replay CORPUS_DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  int files = 0, bad = 0, frames = 0, acks = 0, responses = 0;
  for (const auto& entry : fs::directory_iterator(argv[1])) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
    const auto out = stereowalk::fwtest::run_fuzz_input(data.data(), data.size());
    const std::string name = entry.path().filename().string();
    ++files;
    frames += out.frames;
    acks += out.acks;
    responses += out.responses;
    bool ok = true;
    if (name.rfind("valid_", 0) == 0) ok = out.frames > 0 && out.acks == out.frames;
    if (name.rfind("nack_", 0) == 0) ok = out.responses > 0 && out.acks == 0;
    if (!ok) {
      ++bad;
      std::fprintf(stderr, "%s: %d frames, %d valid, %d responses, %d ACKs\n", name.c_str(),
                   out.frames, out.valid, out.responses, out.acks);
    }
  }
  std::printf("%d corpus files replayed (%d frames, %d responses, %d ACKs), %d not as their "
              "name says\n", files, frames, responses, acks, bad);
  return files > 0 && bad == 0 ? 0 : 1;
}
