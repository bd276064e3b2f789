// `dcada security init`: the identities, CAs, governance and permissions of DDS Security for
// the processes of a run (docs/SECURITY.md), and the launcher's use of them
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/subcommand.h"
#include "common/launch/domain.h"
#include "common/protocol/messages.h"
#include "common/protocol/topics.h"
#include "common/security/pki.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;

std::vector<security::Grant> Grants(int robots) {
  std::vector<security::Grant> grants;
  for (const protocol::TopicGrant& g : protocol::RunGrants(robots)) {
    grants.push_back({g.process, g.publish, g.subscribe});
  }
  return grants;
}

// the governance's domain rule names exactly one domain id
bool GovernanceAllows(const fs::path& dir, int domain) {
  std::ifstream in(dir / "governance.xml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str().find("<id>" + std::to_string(domain) + "</id>") != std::string::npos;
}

}  // namespace

std::vector<std::string> RunIdentities(int robots) {
  std::vector<std::string> names;
  for (const protocol::TopicGrant& g : protocol::RunGrants(robots)) names.push_back(g.process);
  return names;
}

fs::path PrepareSecurity(const std::string& mode, const std::string& security_dir,
                         const fs::path& run, int domain) {
  const security::Protection protection = security::ParseProtection(mode);
  if (protection == security::Protection::kOff) {
    if (!security_dir.empty()) {
      throw std::invalid_argument("--security-dir: given with --security off; drop one of them");
    }
    return {};
  }
  const int robots = protocol::kNumRobots;
  if (security_dir.empty()) {
    // a fresh set for this run only, in the run directory
    fs::path dir = fs::absolute(run / "security");
    fs::remove_all(dir);
    security::PkiOptions o;
    o.domain = static_cast<std::uint32_t>(domain);
    o.protection = protection;
    o.valid_days = 7;
    o.ca_valid_days = 7;
    security::InitSecurityDir(dir, o, Grants(robots));
    return dir;
  }
  // a persistent set (the multi-host case): every identity of the run, for this domain
  fs::path dir = fs::absolute(security_dir);
  if (!GovernanceAllows(dir, domain)) {
    throw std::invalid_argument((dir / "governance.xml").string() + ": does not allow domain " +
                                std::to_string(domain) + "; pass the domain it was made for " +
                                "with --domain, or make it anew: dcada security init " +
                                dir.string() + " --domain " + std::to_string(domain));
  }
  for (const std::string& name : RunIdentities(robots)) security::CheckIdentity(dir, name);
  return dir;
}

int RunSecurityInit(const SecurityInitOptions& opts, std::ostream& out) {
  if (opts.robots < 1 || opts.robots > protocol::kNumRobots) {
    throw std::invalid_argument("--robots: " + std::to_string(opts.robots) +
                                " is out of range; allowed 1.." +
                                std::to_string(protocol::kNumRobots));
  }
  security::PkiOptions o;
  o.domain = static_cast<std::uint32_t>(opts.domain);
  o.protection = security::ParseProtection(opts.protection);
  if (o.protection == security::Protection::kOff) {
    throw std::invalid_argument("--protection: 'off' needs no files; allowed: sign, encrypt");
  }
  o.valid_days = opts.valid_days;
  security::InitSecurityDir(opts.dir, o, Grants(opts.robots));
  out << "dcada security: identities for domain " << opts.domain << " ("
      << security::ProtectionName(o.protection) << ") in " << opts.dir << ":";
  for (const std::string& name : RunIdentities(opts.robots)) out << " " << name;
  out << "\n";
  return 0;
}

Subcommand RegisterSecurity(CLI::App& app) {
  auto opts = std::make_shared<SecurityInitOptions>();
  CLI::App* cmd = app.add_subcommand(
      "security", "DDS Security for distributed runs: identities, CAs, governance, permissions");
  cmd->require_subcommand(1);
  CLI::App* init = cmd->add_subcommand(
      "init",
      "create (or extend) DIR: an identity CA and a permissions CA (reused if DIR has them), "
      "one key and certificate per process (sim_server, robot0..N-1, coordinator), a signed "
      "governance document and one signed permissions document per process, each granting "
      "exactly the topics of its role (docs/SECURITY.md); private keys are written 0600");
  init->add_option("DIR", opts->dir, "the security directory")->required();
  init->add_option("--robots", opts->robots, "robots of the team")->check(WholeNumberIn(1, 4));
  init->add_option("--domain", opts->domain, "the DDS domain id the runs will use")
      ->required()
      ->check(WholeNumberIn(0, launch::kMaxDomainId));
  init->add_option("--protection", opts->protection,
                   "what the governance requires of every topic's data: sign or encrypt")
      ->check(CLI::IsMember({"sign", "encrypt"}));
  init->add_option("--valid-days", opts->valid_days,
                   "validity of the identities and permissions, from now")
      ->check(WholeNumberIn(1, 3650));
  init->footer(
      "Use it with: dcada launch --security-dir DIR --domain D (on every host, the same DIR). "
      "Exit status 0, or 2 on a usage error or a file problem (the message names the file).");
  return Bind(init, opts, &RunSecurityInit);
}

}  // namespace dcada::cli
