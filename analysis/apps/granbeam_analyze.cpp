// granbeam-analyze: reads granbeam HDF5 files and writes gnuplot-readable tables
// (docs/analysis.md). One subcommand per analysis, each in analysis/apps/commands/ (registry.cpp
// lists them and says how to add one). Exit 0 done, 2 bad input with one line naming the file or
// option, 1 anything else.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "analysis/apps/commands/registry.hpp"
#include "sim/core/command_line.hpp"
#include "sim/core/error.hpp"

using namespace granbeam;

namespace {

// An option given with an empty value (`--out ''`) is refused by name: an option not given is
// empty too, so the commands' file checks cannot tell the two apart.
void refuse_empty_values(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands())
    for (const CLI::Option* o : sub->get_options())
      if (o->count() > 0)
        for (const std::string& v : o->results())
          if (v.empty())
            throw InputError(fmt::format("{} {} '': empty value (expected a file name or number)",
                                         sub->get_name(), o->get_name()));
}

int analyze(int argc, char** argv) {
  CLI::App app{"granbeam-analyze: tables (.dat) from granbeam HDF5 files (docs/analysis.md)"};
  app.option_defaults()->always_capture_default();
  app.footer(
      "Tables and their columns: docs/analysis.md; granbeam-analyze SUBCOMMAND --help lists a "
      "subcommand's options and defaults");
  app.require_subcommand(1);
  const analysis::commands::Registry registry(app);
  if (const std::optional<int> stop = parse_command_line(app, argc, argv, "granbeam-analyze"))
    return *stop;
  refuse_empty_values(app);
  const analysis::commands::Command* command = registry.selected();
  if (!command) throw std::logic_error("no subcommand selected");  // require_subcommand(1)
  command->check();  // files, numbers and memory before any work
  command->run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return analyze(argc, argv);
  } catch (const InputError& e) {
    print_error("granbeam-analyze", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granbeam-analyze: error: %s\n", e.what());
    return 1;
  }
}
