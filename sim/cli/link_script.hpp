// SPDX-License-Identifier: Apache-2.0
// Link scripts (`stereowalk link --script`, `stereowalk cosim --link-script`): one command a
// line, checked whole before anything is sent.
//
//   write NAME VALUE            REG_WRITE (a register) or read-modify-write (a field, e.g.
//                               ctrl_enable); NAME as in docs/registers.md, any case
//   read NAME                   REG_READ
//   commit NAME=VALUE ...       one PARAM_COMMIT of the shadowed registers named
//   camera [left|right|both] NAME VALUE
//                               CAM_WRITE (docs/camera-registers.md); both by default
//   status | version | ping [HEX...]
//   raw HEXBYTES...             bytes sent as they are (e.g. "raw 02 05 11 ... 00")
//   sleep MS                    simulated time passes (frames keep streaming)
//   wait-frames N               until the camera has started N frames (cosim)
//   # a comment; blank lines are skipped
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stereowalk/link/link_client.hpp"

namespace stereowalk::cli {

struct ScriptCommand {
  int line = 0;
  std::string text;
  std::string verb;
  std::vector<std::string> args;
  // Resolved at parse time:
  std::vector<std::pair<std::uint8_t, std::uint8_t>> set;  // commit pairs
  std::vector<std::uint8_t> bytes;                         // raw, ping
  std::uint8_t address = 0, value = 0, field_mask = 0, field_lsb = 0;
  bool is_field = false;
  std::vector<int> sensors;  // camera
  long number = 0;           // sleep, wait-frames
};

// Throws InputError naming the file, the line and the problem.
std::vector<ScriptCommand> load_link_script(const std::filesystem::path& path);

// What the script's run needs besides the client.
class ScriptHost {
 public:
  virtual ~ScriptHost() = default;
  virtual void sleep_ms(long ms) = 0;
  virtual void wait_frames(long n) = 0;
};

struct ScriptResult {
  nlohmann::json responses = nlohmann::json::array();
  int refused = 0;  // NACKs and timeouts
};

// Runs the commands; prints each response (unless json) and returns them.
ScriptResult run_link_script(const std::vector<ScriptCommand>& script, link::LinkClient& client,
                             ScriptHost& host, bool print);

// Every FPGA and camera register, read over the link.
nlohmann::json dump_registers(link::LinkClient& client, bool print);

}  // namespace stereowalk::cli
