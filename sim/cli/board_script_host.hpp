// SPDX-License-Identifier: Apache-2.0
// A link script's sleeps and frame waits as simulated time on the board.
#pragma once

#include <chrono>

#include "link_script.hpp"
#include "stereowalk/board/board.hpp"

namespace stereowalk::cli {

class BoardScriptHost final : public ScriptHost {
 public:
  explicit BoardScriptHost(board::Board& board) : board_(board) {}
  void sleep_ms(long ms) override { board_.run_for(std::chrono::milliseconds(ms)); }
  void wait_frames(long n) override { board_.run_until_frames_started(static_cast<int>(n)); }

 private:
  board::Board& board_;
};

}  // namespace stereowalk::cli
