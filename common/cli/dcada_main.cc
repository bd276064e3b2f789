// dcada: the command-line tool (thin main: flags, logging, dispatch)
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "common/cli/commands.h"

int main(int argc, char** argv) {
  using namespace dcada::cli;
  CLI::App app{"dcada: reward-only decentralized sensor adaptation for heterogeneous robot teams"};
  app.require_subcommand(1);
  app.fallthrough();  // global options such as --log-level also work after the subcommand
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "stderr log level: debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  DescribeOptions describe;
  auto* describe_cmd = app.add_subcommand(
      "describe", "print the observation layout and each robot's sensor suite as JSON");
  AddExperimentFlags(describe_cmd, &describe.experiment, /*with_seed=*/false);

  RolloutOptions rollout;
  auto* rollout_cmd = app.add_subcommand(
      "rollout", "run the frozen policy: one JSON line per episode and a summary line");
  AddExperimentFlags(rollout_cmd, &rollout.experiment, /*with_seed=*/true);
  rollout_cmd->add_option("--episodes", rollout.episodes, "number of episodes")
      ->check(CLI::PositiveNumber);
  auto* ckpt = rollout_cmd->add_option(
      "--checkpoint", rollout.checkpoint,
      "policy checkpoint (default: the shipped checkpoint of the environment if present)");
  auto* rnd = rollout_cmd->add_flag("--random-policy", rollout.random_policy,
                                    "use the policy initialised from --seed");
  auto* zero = rollout_cmd->add_flag("--zero-action", rollout.zero_action,
                                     "use a policy that always outputs the zero action");
  ckpt->excludes(rnd)->excludes(zero);
  rnd->excludes(zero);
  rollout_cmd->add_option("--format", rollout.format, "stdout format: jsonl or table")
      ->check(CLI::IsMember({"jsonl", "table"}));
  rollout_cmd->add_option("--out", rollout.out_file, "also write the JSON lines to this file");

  CLI11_PARSE(app, argc, argv);

  auto logger = spdlog::stderr_color_mt("dcada");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    if (describe_cmd->parsed()) return RunDescribe(describe, std::cout);
    if (rollout_cmd->parsed()) return RunRollout(rollout, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "dcada: error: " << e.what() << "\n";
    return 2;
  }
  return 1;
}
