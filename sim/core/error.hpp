#pragma once
// One exception type for bad input: the message is the error a user sees, one line per
// problem (a config with several problems lists them all).
#include <cstdio>
#include <stdexcept>
#include <string>

namespace granbeam {

// Exit codes of every executable (docs/checkpoint-format.md, "Exit codes").
inline constexpr int kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitInterrupted = 3,
                     kExitUnstable = 4;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Prints `what` to stderr as one "<exe>: error: LINE" for each of its lines.
inline void print_error(const char* exe, const std::string& what) {
  std::size_t start = 0;
  do {
    const std::size_t end = what.find('\n', start);
    const std::string line =
        what.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::fprintf(stderr, "%s: error: %s\n", exe, line.c_str());
    start = end == std::string::npos ? std::string::npos : end + 1;
  } while (start != std::string::npos);
}

}  // namespace granbeam
