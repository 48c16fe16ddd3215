// SPDX-License-Identifier: Apache-2.0
// `stereowalk link`: the host's link client against the simulated board (the firmware as the
// microcontroller, the FPGA (Verilated RTL or model engine), the camera sensors), applying a
// script.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "board_script_host.hpp"
#include "commands.hpp"
#include "link_script.hpp"
#include "stereowalk/board/board.hpp"
#include "stereowalk/link/link_client.hpp"

namespace stereowalk::cli {
namespace {

struct LinkCliOptions {
  std::filesystem::path script;
  std::string engine = board::rtl_available() ? "rtl" : "model";
  int baud = 115200;
  bool json = false;
};

int run_link(const LinkCliOptions& o) {
  const std::vector<ScriptCommand> script = load_link_script(o.script);  // all checked first
  board::BoardOptions bo;
  bo.baud = o.baud;
  if (o.engine == "rtl" && !board::rtl_available())
    throw InputError("--engine rtl: this build has no RTL (configured with STEREOWALK_RTL=OFF)");
  bo.fpga = o.engine == "rtl" ? board::FpgaKind::kRtl : board::FpgaKind::kModel;
  board::Board board(bo);
  link::LinkClient client(board);
  BoardScriptHost host(board);
  const ScriptResult result = run_link_script(script, client, host, !o.json);
  if (!o.json) std::printf("link: register dump\n");
  const nlohmann::json dump = dump_registers(client, !o.json);
  const auto& cc = client.counters();
  const double sim_ms = static_cast<double>(board.now().count()) / 1000.0;
  if (o.json) {
    const nlohmann::json j = {{"responses", result.responses},
                              {"refused", result.refused},
                              {"registers", dump},
                              {"client", {{"requests", cc.requests}, {"retries", cc.retries},
                                          {"timeouts", cc.timeouts}, {"discarded", cc.discarded}}},
                              {"baud", o.baud},
                              {"engine", o.engine},
                              {"simulated_ms", sim_ms}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("link: %zu commands, %d refused; client: %ld requests, %ld retries, %ld "
                "timeouts; %.1f ms of board time at %d baud\n",
                script.size(), result.refused, cc.requests, cc.retries, cc.timeouts, sim_ms,
                o.baud);
  }
  return result.refused == 0 ? 0 : 1;
}

}  // namespace

void add_link_command(CLI::App& app) {
  auto opts = std::make_shared<LinkCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "link", "Apply a link script to the simulated board (firmware, RTL, cameras) over its UART");
  cmd->add_option("--script", opts->script, "The script, one command a line (see README)")
      ->required();
  cmd->add_option("--engine", opts->engine,
                  "The board's FPGA: rtl (Verilated, the default when built) or model (the "
                  "register block and the bit-accurate model; fast)")
      ->check(CLI::IsMember({"rtl", "model"}));
  cmd->add_option("--baud", opts->baud, "UART baud rate (default 115200)")
      ->check(CLI::Range(1200, 3000000));
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([opts] {
    // Exit status 1: a command was refused (NACK) or not answered.
    if (run_link(*opts) != 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace stereowalk::cli
