// `dcada checkpoint rehash`: the content hash for checkpoints written before they carried one
#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>

#include "common/cli/commands.h"
#include "common/cli/subcommand.h"
#include "common/config/checkpoint.h"

namespace dcada::cli {

int RunCheckpointRehash(const CheckpointRehashOptions& opts, std::ostream& out) {
  for (const std::string& file : opts.files) {
    const bool added = config::RehashCheckpoint(file);
    out << file << ": " << (added ? "content hash added" : "content hash present and correct")
        << "\n";
  }
  return 0;
}

Subcommand RegisterCheckpoint(CLI::App& app) {
  auto opts = std::make_shared<CheckpointRehashOptions>();
  CLI::App* cmd = app.add_subcommand("checkpoint", "policy checkpoints (docs/CONFIG.md)");
  cmd->require_subcommand(1);
  CLI::App* rehash = cmd->add_subcommand(
      "rehash",
      "add the content hash to checkpoints written before checkpoints carried one; every other "
      "field stays as it is. Use it only on files you trust: the hash then vouches for them");
  rehash->add_option("FILE", opts->files, "checkpoint files")->required();
  rehash->footer(
      "A file whose hash is present and matches is left alone; one whose hash does not match, "
      "or with a non-finite weight, is an error. Exit status 0, or 2 naming the file.");
  return Bind(rehash, opts, &RunCheckpointRehash);
}

}  // namespace dcada::cli
