#pragma once
// The command-line contract of every granbeam executable: --help prints and exits 0; a bad
// command line is one line "<exe>: error: <what>" on stderr and exit status kExitBadInput, like
// any bad input (docs/checkpoint-format.md, "Exit codes").
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/core/error.hpp"

namespace granbeam {

// Parses argv into app, then runs checks(), which throws a CLI::ParseError (e.g.
// CLI::RequiredError) for a rule CLI11 cannot state. Returns the exit status when the
// program must stop now (0 after --help, kExitBadInput after a bad command line), and nothing
// when it goes on.
template <class Checks>
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* exe,
                                      Checks&& checks) {
  try {
    app.parse(argc, argv);
    checks();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // CLI11 checks the required options before it looks at arguments it does not know, so
    // "--ot x" would be reported as "--out is required": an unknown argument, the likelier
    // mistake, is named first.
    std::vector<std::string> unknown = app.remaining(true);
    if (dynamic_cast<const CLI::RequiredError*>(&e) && !unknown.empty()) {
      std::string list;
      for (const std::string& u : unknown) list += (list.empty() ? "" : " ") + u;
      std::fprintf(stderr, "%s: error: The following arguments were not expected: %s\n", exe,
                   list.c_str());
      return kExitBadInput;
    }
    std::fprintf(stderr, "%s: error: %s\n", exe, e.what());
    return kExitBadInput;
  }
  return std::nullopt;
}

inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* exe) {
  return parse_command_line(app, argc, argv, exe, [] {});
}

}  // namespace granbeam
