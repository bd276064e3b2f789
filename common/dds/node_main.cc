#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <nlohmann/json.hpp>

#include "common/config/config_error.h"
#include "common/core/atomic_file.h"
#include "common/core/build_info.h"
#include "common/dds/node.h"
#include "common/dds/node_base.h"
#include "common/dds/node_files.h"
#include "common/dds/stop_signal.h"
#include "common/policy/policy_source.h"
#include "common/security/pki.h"

namespace dcada::dds {
namespace {

std::string HostName() {
  char name[256] = {0};
  if (::gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

}  // namespace

int NodeMain(int argc, char** argv, Role role, NodeRun run) {
  const char* what = role == Role::kSimulator ? "the simulator server"
                     : role == Role::kRobot   ? "one robot agent"
                                              : "the coordinator";
  CLI::App app{std::string("dcada: ") + what +
               " of a distributed run over Cyclone DDS (normally started by deploy/dcada-launch)"};
  std::string config_path;
  NodeOptions options;
  std::string run_dir;
  std::string log_level = "info";
  app.add_option("--config", config_path, "the run's resolved experiment (RUN/experiment.pbtxt)")
      ->required();
  app.add_option("--domain", options.domain, "DDS domain id of the run")
      ->required()
      ->check(CLI::Range(0, 232));
  app.add_option("--run-dir", run_dir, "run directory (results, proc/<name>.json)")->required();
  if (role == Role::kRobot) {
    app.add_option("--robot", options.robot, "robot index")->required()->check(CLI::Range(0, 3));
  }
  app.add_option("--security-dir", options.security_dir,
                 "DDS Security: the directory of the run's identities, governance and "
                 "permissions (dcada security init; docs/SECURITY.md); none: no security")
      ->check(CLI::ExistingDirectory);
  app.add_option("--resume-checkpoint", options.resume_checkpoint,
                 "continue the run of --run-dir from this checkpoint of its journal (0: from the "
                 "start; the launcher chooses it, docs/FAULTS.md)")
      ->check(CLI::Range(0U, 1000000000U));
  app.add_option("--host", options.host,
                 "the name of the host this process runs on, as the launch plan names it "
                 "(default: the machine's host name); the coordinator names it when the "
                 "process's experiment or policy differs from its own");
  app.add_option("--log-level", log_level, "stderr log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  // --help exits 0; a usage error exits 2 (the documented status)
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  auto logger = spdlog::stderr_color_mt("dcada");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S.%e] [%l] %v");
  spdlog::set_level(spdlog::level::from_str(log_level));
  // SIGINT and SIGTERM stop the node through its waitset: it reports its failure to the others
  // and writes proc/<name>.json (blocked from here on in every thread: before any starts)
  const StopSignal stop_signal;
  std::signal(SIGPIPE, SIG_IGN);

  options.run_dir = run_dir;
  options.command_line = core::JoinCommandLine(argc, argv);
  const std::string name = internal::ProcessName(role, options.robot);
  nlohmann::ordered_json proc = {{"name", name},
                                 {"role", internal::NodeName(role, options.robot)},
                                 {"pid", getpid()},
                                 {"domain", options.domain}};
  int status = 0;
  try {
    options.experiment = config::LoadExperiment(config_path);
    if (options.host.empty()) options.host = HostName();
    options.experiment_sha256 =
        security::Sha256Hex(config::ExperimentIdentityText(options.experiment));
    options.policy_sha256 = policy::CheckpointContentHash(options.experiment);
    proc["host"] = options.host;
    proc["experiment_sha256"] = options.experiment_sha256;
    proc["policy_sha256"] = options.policy_sha256;
    const NodeCounters counters = run(options);
    proc["status"] = "ok";
    proc["counters"] = internal::CountersJson(counters, options.experiment.transport);
  } catch (const config::ConfigError& e) {
    spdlog::error("error: {}", e.what());
    proc["status"] = "failed";
    proc["error"] = e.what();
    status = 2;
  } catch (const std::exception& e) {
    spdlog::error("error: {}", e.what());
    proc["status"] = "failed";
    proc["error"] = e.what();
    status = 1;
  }
  try {
    std::filesystem::create_directories(options.run_dir / "proc");
    core::WriteFileAtomic(options.run_dir / "proc" / (name + ".json"), proc.dump(2) + "\n");
  } catch (const std::exception& e) {
    spdlog::error("error: writing proc/{}.json: {}", name, e.what());
    if (status == 0) status = 1;
  }
  return status;
}

}  // namespace dcada::dds
