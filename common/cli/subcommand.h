#pragma once
// The subcommands of the dcada tool: each command file registers its own flags and options on
// the tool's CLI::App and hands back how to run it; the main only dispatches.

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace dcada::cli {

struct ExperimentFlags;
struct RunOptions;

/// A registered subcommand: `app` tells whether the command line chose it (app->parsed()),
/// `run` runs it with the flags parsed into the command's own options.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(const std::string& command_line, std::ostream& out)> run;
};

/// The Subcommand that runs `run` over `opts` once cmd's flags are parsed into it (the options
/// are shared by those flag bindings and the closure); options with a command_line member get
/// the tool's command line.
template <class Options>
Subcommand Bind(CLI::App* cmd, std::shared_ptr<Options> opts,
                int (*run)(const Options&, std::ostream&)) {
  return {cmd, [opts, run](const std::string& command_line, std::ostream& out) {
            if constexpr (requires { opts->command_line = command_line; }) {
              opts->command_line = command_line;
            }
            return run(*opts, out);
          }};
}

Subcommand RegisterDescribe(CLI::App& app);
Subcommand RegisterRollout(CLI::App& app);
Subcommand RegisterPretrain(CLI::App& app);
Subcommand RegisterRun(CLI::App& app);
Subcommand RegisterLaunch(CLI::App& app);
Subcommand RegisterSweep(CLI::App& app);
Subcommand RegisterReport(CLI::App& app);
Subcommand RegisterWire(CLI::App& app);
Subcommand RegisterQosSweep(CLI::App& app);
Subcommand RegisterSecurity(CLI::App& app);
Subcommand RegisterCheckpoint(CLI::App& app);
Subcommand RegisterTop(CLI::App& app);

/// Adds --config (named config_flag), --env, --level and --stress, and --seed when with_seed.
void AddExperimentFlags(CLI::App& cmd, ExperimentFlags* flags, bool with_seed,
                        const std::string& config_flag = "--config");

/// The flags of one experiment run, registered once for `run`, `launch` and `qos-sweep`: the
/// experiment flags with --seed, then --method, --ablation, --budget and --checkpoint. Each
/// command adds its own --out and the flags only it has.
void AddRunFlags(CLI::App& cmd, RunOptions* run, const std::string& config_flag = "--config");

/// --overwrite of `run` and `launch`: an earlier run's results in --out are removed first.
void AddOverwriteFlag(CLI::App& cmd, RunOptions* run);

}  // namespace dcada::cli
