// dcada: the command-line tool (thin main: flags, logging, dispatch)
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "common/cli/commands.h"
#include "common/core/build_info.h"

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

  PretrainOptions pretrain;
  auto* pretrain_cmd = app.add_subcommand(
      "pretrain", "A2C pretraining of the shared policy under H0; writes a checkpoint");
  pretrain_cmd->add_option("--env", pretrain.env, "warehouse, search_rescue or mapping")
      ->required();
  pretrain_cmd->add_option("--out", pretrain.out, "checkpoint file to write")->required();
  pretrain_cmd->add_option("--steps", pretrain.steps, "joint environment steps")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pretrain_cmd->add_option("--seed", pretrain.seed, "training seed")->capture_default_str();
  pretrain_cmd->add_option("--level", pretrain.level, "sensor level to train under")
      ->capture_default_str();
  pretrain_cmd->add_option("--curve", pretrain.curve,
                           "training-curve CSV (default: <out>.curve.csv)");
  pretrain_cmd->add_option("--envs", pretrain.num_envs, "parallel episodes")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  pretrain_cmd->add_option("--n-steps", pretrain.n_steps, "steps per env between updates")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  pretrain_cmd->add_option("--lr", pretrain.learning_rate, "policy learning rate (Adam)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pretrain_cmd->add_option("--entropy-coef", pretrain.entropy_coef, "entropy regularisation")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  pretrain_cmd
      ->add_option("--threads", pretrain.threads, "worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  pretrain_cmd
      ->add_option("--eval-episodes", pretrain.eval_episodes, "episodes of the final evaluation")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pretrain_cmd->add_option("--eval-seed", pretrain.eval_seed, "run seed of the final evaluation")
      ->capture_default_str();
  pretrain_cmd
      ->add_option("--eval-every", pretrain.eval_every,
                   "steps between validations of the deterministic policy; the best is saved")
      ->capture_default_str();
  pretrain_cmd
      ->add_option("--validation-episodes", pretrain.validation_episodes, "episodes per validation")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pretrain_cmd
      ->add_option("--validation-seed", pretrain.validation_seed,
                   "run seed of the validation episodes")
      ->capture_default_str();
  pretrain_cmd
      ->add_option("--progress-seconds", pretrain.progress_seconds,
                   "seconds between progress lines")
      ->capture_default_str();

  RunOptions run;
  auto* run_cmd = app.add_subcommand(
      "run",
      "one budgeted experiment in this process; writes summary.json, episodes.jsonl and "
      "metadata.json");
  AddExperimentFlags(run_cmd, &run.experiment, /*with_seed=*/true);
  run_cmd->add_option("--method", run.method,
                      "method: dcada, shared, obs_norm, random_perturb or local_ft");
  run_cmd->add_option("--ablation", run.ablation,
                      "dcada ablation: no_crn, m1, m4, always_best, short_tc or long_tc");
  run_cmd->add_option("--budget", run.budget, "joint environment steps of the run");
  run_cmd->add_option("--checkpoint", run.checkpoint,
                      "policy checkpoint (default: the shipped checkpoint of the environment, or "
                      "the policy initialised from --seed when there is none)");
  run_cmd->add_option("--out", run.out, "result directory")->required();
  run_cmd
      ->add_option("--progress-seconds", run.progress_seconds,
                   "seconds between progress lines on stderr (0: none)")
      ->capture_default_str();

  LaunchOptions launch_opts;
  auto* launch_cmd = app.add_subcommand(
      "launch",
      "the distributed run: simulator, four robot agents and coordinator as processes over "
      "Cyclone DDS; writes the same results as run plus processes.json");
  AddLaunchFlags(launch_cmd, &launch_opts);

  SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand(
      "sweep",
      "run the experiments of a plan (configs/sweeps/*.pbtxt) into DIR/runs/...; re-running "
      "resumes, skipping finished runs");
  sweep_cmd->add_option("--plan", sweep.plan, "sweep plan (protobuf text, dcada.schema.SweepPlan)")
      ->required();
  sweep_cmd
      ->add_option("--jobs", sweep.jobs,
                   "runs at a time, one thread each (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sweep_cmd
      ->add_option("--out", sweep.out,
                   "sweep directory: runs/<env>/<level>/<method>[-<ablation>]/<stress>/seed<N>/ "
                   "and sweep.json")
      ->required();
  sweep_cmd->add_option("--shard", sweep.shard,
                        "K/N: only the runs whose index in the plan is K-1 mod N; shards 1/N..N/N "
                        "together are the whole sweep");
  sweep_cmd
      ->add_option("--budget", sweep.budget,
                   "joint environment steps per run (overrides the plan's budget)")
      ->check(CLI::PositiveNumber);
  sweep_cmd->footer(
      "A run is finished when its summary.json exists. Ctrl-C or SIGTERM stops between two "
      "rollouts: finished runs stay, the interrupted ones are redone by the same command. "
      "Exit status 0 when every run has finished, 130 when stopped.");

  ReportOptions report;
  auto* report_cmd = app.add_subcommand(
      "report",
      "tables (report.md and CSV) and figures (PNG) from every summary.json under the sweep "
      "directories");
  report_cmd->add_option("dirs", report.dirs, "sweep directories (several are merged)")
      ->required()
      ->check(CLI::ExistingDirectory);
  report_cmd->add_option("--out", report.out, "report directory (default: <first DIR>/report)");
  report_cmd->add_flag("!--no-plots", report.plots, "write the tables only");
  report_cmd->add_option("--python", report.python,
                         "python3 with matplotlib for the figures (default: /usr/bin/python3)");

  WireOptions wire_opts;
  auto* wire_cmd = app.add_subcommand(
      "wire", "attribute a run's captured RTPS traffic to channels and kinds: wire.json, wire.md");
  wire_cmd->add_option("run_dir", wire_opts.run_dir, "run directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  wire_cmd->add_option("--pcap", wire_opts.pcap, "capture file (default: RUN_DIR/capture.pcap)");

  QosSweepOptions qos_sweep;
  auto* qos_sweep_cmd = app.add_subcommand(
      "qos-sweep",
      "launch the same experiment under several transport variants (reliable vs best effort, "
      "keep-last depth, packet loss) and tabulate steps/s, step RTT, wire bytes, retransmits, "
      "fallbacks and the task metrics");
  AddQosSweepFlags(qos_sweep_cmd, &qos_sweep);

  CLI11_PARSE(app, argc, argv);
  pretrain.command_line = dcada::core::JoinCommandLine(argc, argv);
  run.command_line = pretrain.command_line;
  sweep.command_line = pretrain.command_line;
  qos_sweep.command_line = pretrain.command_line;

  auto logger = spdlog::stderr_color_mt("dcada");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    if (describe_cmd->parsed()) return RunDescribe(describe, std::cout);
    if (rollout_cmd->parsed()) return RunRollout(rollout, std::cout);
    if (pretrain_cmd->parsed()) return RunPretrain(pretrain, std::cout);
    if (run_cmd->parsed()) return RunRun(run, std::cout);
    if (launch_cmd->parsed()) return RunLaunch(launch_opts, std::cout);
    if (sweep_cmd->parsed()) return RunSweep(sweep, std::cout);
    if (report_cmd->parsed()) return RunReport(report, std::cout);
    if (wire_cmd->parsed()) return RunWire(wire_opts, std::cout);
    if (qos_sweep_cmd->parsed()) return RunQosSweep(qos_sweep, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "dcada: error: " << e.what() << "\n";
    return 2;
  }
  return 1;
}
