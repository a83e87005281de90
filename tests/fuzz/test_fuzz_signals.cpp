// Fuzz family "signals and I/O failures": a signal during a long set-up phase stops at once, a
// full disk is an I/O error naming the file (never a crash), and neither leaves a file behind or
// touches an existing output.
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "tests/fuzz/fixtures.hpp"

using namespace granbeam;
using namespace granbeam::fuzz;

namespace {
// The outcome of a shell command sent SIGTERM after a delay: its wait status, the seconds from
// the signal to its exit, and its log (d / "log.txt", which the command writes and this removes).
struct SignalledRun {
  int status = 0;
  double waited = 0.0;
  std::string log;
};

// `sh -c cmd` as a child process; its pid.
pid_t spawn_shell(const std::string& cmd) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
    ::_exit(127);
  }
  return pid;
}

SignalledRun sigterm_after(const fs::path& d, const std::string& cmd, int delay_ms) {
  SignalledRun r;
  const pid_t pid = spawn_shell(cmd);
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  ::waitpid(pid, &r.status, 0);
  r.waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.log = read_bytes(d / "log.txt");
  fs::remove(d / "log.txt");
  return r;
}

// Seconds from the start of a shell command to the first appearance of `marker` in its log
// (d / "log.txt"); the command is then killed. This measures how long a
// set-up phase lasts on the machine at hand, so that a signal can be timed to fall inside it
// whatever the machine's speed.
double seconds_until_logged(const fs::path& d, const std::string& cmd, const std::string& marker) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn_shell(cmd);
  const auto logged = [&] { return read_bytes(d / "log.txt").find(marker) != std::string::npos; };
  int status = 0;
  bool ended = false;  // once set, the log is read one more time before giving up
  while (!logged()) {
    if (ended)
      throw std::runtime_error("the timing run ended without logging '" + marker +
                               "': " + read_bytes(d / "log.txt"));
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) {
      ::kill(pid, SIGKILL), ::waitpid(pid, &status, 0);
      throw std::runtime_error("the timing run ran 120 s without logging '" + marker + "'");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ended = ::waitpid(pid, &status, WNOHANG) != 0;  // its pid, or -1: nothing left to wait for
  }
  const double seen = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ended) ::kill(pid, SIGKILL), ::waitpid(pid, &status, 0);
  return seen;
}

// `command` (run in a fresh folder `name`, its output o.h5 over a previous one, its log to
// log.txt) sent SIGTERM at `fraction` of the time a first run of it on this machine takes to log
// the line that ends the scene's construction: it exits 3 within `max_wait` seconds of the
// signal, its one-line message names `phase`, and the folder is as it was (a fixed delay fell
// after the set-up on a faster machine).
void expect_setup_signal_stops(const std::string& name, const std::string& command, double fraction,
                               const std::string& phase, double max_wait) {
  const std::string tail = " && " + command + " --out o.h5 > log.txt 2>&1";
  const fs::path timing = case_dir(name + "_timing");
  const double built =
      seconds_until_logged(timing, "cd " + timing.string() + tail, "particles, effects:");
  fs::remove_all(timing);
  const fs::path d = case_dir(name);
  write_bytes(d / "o.h5", "previous output\n");
  const auto before = snapshot(d);
  const SignalledRun r =
      sigterm_after(d, "cd " + d.string() + tail, static_cast<int>(1000.0 * fraction * built));
  EXPECT_TRUE(WIFEXITED(r.status)) << r.log;
  if (WIFEXITED(r.status)) {
    EXPECT_EQ(WEXITSTATUS(r.status), 3) << r.log;
  }
  EXPECT_NE(r.log.find("SIGTERM received during " + phase), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("nothing written"), std::string::npos) << r.log;
  EXPECT_LT(r.waited, max_wait) << r.log;
  EXPECT_EQ(snapshot(d), before) << r.log;
  fs::remove_all(d);
}
}  // namespace

// 400,000 grains in a large box: placement alone takes about two seconds, nearly all the time to
// the scene's construction; the signal falls at a third of it.
TEST(FuzzSignals, SigtermDuringRandomPlacement_ExitsThreeAtOnceWithNothingWritten) {
  expect_setup_signal_stops("setup_signal",
                            "exec " + exe("granbeam-run") + " --config " + kScene +
                                " --set particles.0.random.count=400000"
                                " --set particles.0.random.box_min=[-1,-1,-1]"
                                " --set particles.0.random.box_max=[1,1,1]"
                                " --set membrane.lo=[-1.1,-1.1,-1.1]"
                                " --set membrane.hi=[1.1,1.1,1.1] --set membrane.edge_length=0.2",
                            1.0 / 3.0, "random placement", 5.0);
}

// A membrane of ~6e5 vertices: its mesh and its springs (mesh_edges sorts ~2e6 edges) take about
// half a second, the first neighbour lists and forces a little more. A signal in any of them stops
// with exit 3 and nothing written; before, one after the mesh loop went unnoticed until the first
// step, which wrote <out>.interrupted.h5. The signal falls at a quarter of the time to the
// scene's construction (any phase of the set-up will do).
TEST(FuzzSignals, SigtermDuringMembraneSetUp_ExitsThreeWithNothingWritten) {
  expect_setup_signal_stops("setup_signal_membrane",
                            "GRANBEAM_MEMORY_LIMIT=8G exec " + exe("granbeam-run") + " --config " +
                                kScene + " --set membrane.edge_length=8e-5 --set run.duration=1e-9",
                            0.25, "", 3.0);
}

TEST(FuzzSignals, DiskFullWhileWritingFrames_ExitsOneNamingTheFileAndLeavesNothing) {
  // A file-size limit makes writes fail as on a full disk (SIGXFSZ ignored: write() returns
  // EFBIG). Before: "HDF5 error: write frame" without the file, then SIGSEGV at exit.
  const fs::path d = case_dir("disk_full");
  write_bytes(d / "o.h5", "previous output\n");
  for (const int blocks : {64, 300, 2000}) {
    expect_clean_failure(d,
                         "sh -c \"trap '' XFSZ; ulimit -f " + std::to_string(blocks) + "; exec " +
                             scene_run("--set run.output_interval=1e-5 --out o.h5") + "\"",
                         1, {"o.h5", "disk full"}, fmt::format("ulimit -f {}", blocks));
  }
  fs::remove_all(d);
}
