#pragma once
// granbeam-analyze's commands, added to its CLI11 app in the order of registry.cpp's list.
#include <CLI/CLI.hpp>

#include <memory>
#include <utility>
#include <vector>

#include "analysis/apps/commands/command.hpp"

namespace granbeam::analysis::commands {

class Registry {
 public:
  // Adds every command's subcommand and options to app.
  explicit Registry(CLI::App& app);
  // The command whose subcommand the parse selected; nullptr before a parse or when none was.
  const Command* selected() const;

 private:
  std::vector<std::pair<CLI::App*, std::unique_ptr<Command>>> commands_;
};

}  // namespace granbeam::analysis::commands
