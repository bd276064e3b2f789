// dcada: the command-line tool (thin main: flags, logging, dispatch); each subcommand registers
// its own flags (common/cli/*_command.cc)
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <vector>

#include "common/cli/subcommand.h"
#include "common/core/build_info.h"

namespace {

int Run(int argc, char** argv) {
  namespace cli = dcada::cli;
  CLI::App app{"dcada: reward-only decentralized sensor adaptation for heterogeneous robot teams"};
  app.require_subcommand(1);
  app.fallthrough();  // global options such as --log-level also work after the subcommand
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "stderr log level: debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  const std::vector<cli::Subcommand> commands = {
      cli::RegisterDescribe(app), cli::RegisterRollout(app),    cli::RegisterPretrain(app),
      cli::RegisterRun(app),      cli::RegisterLaunch(app),     cli::RegisterSweep(app),
      cli::RegisterReport(app),   cli::RegisterWire(app),       cli::RegisterQosSweep(app),
      cli::RegisterSecurity(app), cli::RegisterCheckpoint(app), cli::RegisterTop(app)};

  // --help prints and exits 0; every command-line error exits 2, as documented
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const std::string command_line = dcada::core::JoinCommandLine(argc, argv);

  auto logger = spdlog::stderr_color_mt("dcada");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    for (const cli::Subcommand& c : commands) {
      if (c.app->parsed()) return c.run(command_line, std::cout);
    }
  } catch (const std::exception& e) {
    std::cerr << "dcada: error: " << e.what() << "\n";
    return 2;
  }
  return 1;
}

}  // namespace

// a failure outside a command (registering flags, setting up logging) must not escape main
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dcada: fatal: " << e.what() << "\n";
    return 1;
  }
}
