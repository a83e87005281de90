#pragma once
// The checkpoint signals (SIGINT, SIGTERM, SIGUSR1) as a flag that the run loop and long set-up
// phases poll: the run loop checkpoints at the next step boundary, a set-up phase (membrane mesh,
// random placement) stops at once with nothing written.
#include <csignal>
#include <stdexcept>
#include <string>

namespace granbeam {

// Thrown by throw_if_interrupted(); executables exit with 3 (interrupted).
struct SetupInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The signal received since the handlers were installed (0: none).
int pending_signal();
// Called by the signal handler.
void set_pending_signal(int sig);
// "SIGINT", "SIGTERM", "SIGUSR1" or "signal".
const char* signal_name(int sig);
// Throws SetupInterrupted naming the signal and `phase` when a signal is pending.
void throw_if_interrupted(const std::string& phase);

}  // namespace granbeam
