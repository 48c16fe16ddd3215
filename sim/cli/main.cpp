// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "stereowalk/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"stereowalk: stereo head (FPGA engine, firmware) and humanoid navigation stack"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stereowalk 0.1.0");
  stereowalk::cli::add_render_command(app);
  stereowalk::cli::add_match_command(app);
  stereowalk::cli::add_evaluate_command(app);
#ifdef STEREOWALK_HAS_RTL
  stereowalk::cli::add_cosim_command(app);
#endif
  stereowalk::cli::add_link_command(app);
  stereowalk::cli::add_floor_command(app);
  stereowalk::cli::add_evaluate_floor_command(app);
  stereowalk::cli::add_plan_command(app);
  stereowalk::cli::add_nav_command(app);
  stereowalk::cli::add_calibrate_command(app);
  stereowalk::cli::add_rectify_map_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own failure status (cosim: 1 on a mismatch)
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const stereowalk::Error& e) {
    // Input, files and calibration: the user's to mend (2). The link: the head did not do what
    // was asked (1, as a refused request in `link`).
    if (e.kind() == stereowalk::ErrorKind::kLink) {
      std::fprintf(stderr, "stereowalk: error: link: %s\n", e.what());
      return 1;
    }
    std::fprintf(stderr, "stereowalk: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stereowalk: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
