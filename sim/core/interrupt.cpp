#include "sim/core/interrupt.hpp"

#include <fmt/format.h>

namespace granbeam {

namespace {
volatile std::sig_atomic_t g_signal = 0;
}  // namespace

int pending_signal() {
  return g_signal;
}

void set_pending_signal(int sig) {
  g_signal = sig;
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGUSR1:
      return "SIGUSR1";
    default:
      return "signal";
  }
}

void throw_if_interrupted(const std::string& phase) {
  if (const int sig = g_signal)
    throw SetupInterrupted(fmt::format(
        "{} received during {}: stopped before the run, nothing written", signal_name(sig), phase));
}

}  // namespace granbeam
