// SPDX-License-Identifier: Apache-2.0
// Subcommands of the `stereowalk` binary. Each add_* registers its options and its callback.
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "stereowalk/error.hpp"

namespace stereowalk::cli {

// Bad input from the user (a file, an option value): one message, exit status 2, and no
// output files written.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ErrorKind::kInput, message) {}
};

void add_render_command(CLI::App& app);
void add_match_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_cosim_command(CLI::App& app);
void add_link_command(CLI::App& app);
void add_floor_command(CLI::App& app);
void add_evaluate_floor_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_nav_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_rectify_map_command(CLI::App& app);

}  // namespace stereowalk::cli
