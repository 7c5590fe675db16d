// dualpick: one program, subcommands by verb (see commands/commands.h).
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <map>

#include "commands/commands.h"
#include "run/provenance.h"

int main(int argc, char** argv) {
  // Off-screen rendering only: never look for a display.
  setenv("MUJOCO_GL", "osmesa", 0);
  dualpick::eval::recordCommandLine(argc, argv);
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug shows the diagnostics
  CLI::App app{"dualpick: autonomous dual-arm picking with CENTAURO (MuJoCo simulation or the real robot)"};
  app.set_version_flag("--version", std::string(dualpick::eval::buildCommit()), "Print the build's commit and exit");
  app.require_subcommand(1);
  std::map<CLI::App*, dualpick::eval::Runner> runners;
  for (const auto& command : dualpick::eval::commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    runners[sub] = command.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 1;
}
