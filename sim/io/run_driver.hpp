#pragma once
// The run loop shared by every executable: steps a Simulation to its end step, writes frames,
// watches stability, checkpoints on SIGINT/SIGTERM/SIGUSR1, reports progress, records cost.
#include <functional>
#include <string>

#include "sim/core/error.hpp"
#include "sim/engine/simulation.hpp"
#include "sim/io/provenance.hpp"
#include "sim/io/trajectory_writer.hpp"

namespace granbeam {

// --checkpoint-minutes of every executable: the default period of DriveOptions::checkpoint_minutes.
inline constexpr double kDefaultCheckpointMinutes = 30.0;
inline constexpr const char* kCheckpointMinutesHelp =
    "write a resumable <out stem>.interrupted.h5 every this many minutes of wall time (0: only "
    "on SIGINT/SIGTERM/SIGUSR1)";

struct DriveOptions {
  std::string out_path;
  std::string command_line;
  int threads = 1;
  long long end_step = 0;      // absolute step at which the run is complete
  long long stop_step = 0;     // stop here (--until); <= end_step
  long long output_every = 1;  // steps between frames
  long long watchdog_interval = 1000;
  double max_speed = 100.0;  // m/s
  bool bench = false;
  long long bench_warmup_steps = 0, bench_timed_steps = 0;
  std::string resumed_note;  // added to the checkpoint note
  // The cost of everything before this loop (earlier phases of the stage, earlier segments of a
  // resumed run); the output records it plus this loop's wall time, CPU time and steps.
  RunCost carried;
  OutputOptions output;
  // Optional stage logic, checked every check_interval steps (and at the end): returns true when
  // the stage is done before end_step (e.g. a target volume fraction reached).
  std::function<bool(Simulation&)> finished;
  long long check_interval = 100;
  // A signal received before the writer is created stops with SetupInterrupted (exit 3, nothing
  // written); false where an earlier phase wrote a file: the loop then checkpoints at once.
  bool signal_in_setup_stops = true;
  // Frames at steps s with (s - frame_origin) % output_every == 0 (plus the first and last).
  long long frame_origin = 0;
  // Optional stage hooks: before every step; after every frame written; once before a complete
  // or interrupted output is closed (the open file, e.g. to add datasets).
  std::function<void(Simulation&)> before_step;
  std::function<void(const Simulation&)> after_frame;
  std::function<void(hid_t)> before_close;
  // Where a signal checkpoint goes (default <out stem>.interrupted.h5) and the --out its
  // continuation should name (default out_path): a stage's intermediate output sets both.
  std::string interrupted_path, resume_out;
  // Periodic checkpoints: at the first on-grid frame after this much wall time (since the start
  // or the last one) a complete copy of the output so far goes to interrupted_path, so that a
  // SIGKILL, OOM kill or node failure loses at most that much work. 0: never.
  double checkpoint_minutes = 0.0;
  // Optional: how far a stage that ends on a criterion has come (bending: epsilon / epsilon_max),
  // in [0, 1], NaN while not known. The progress line then estimates the time left from it
  // (end_step is only the bound such a stage plans for) and names it `progress_what`.
  std::function<double()> progress;
  std::string progress_what;
};

// Seconds left of a run whose progress went from f0 to f over `elapsed` seconds, at that pace;
// NaN unless 0 <= f0 < f <= 1 and elapsed > 0.
double progress_eta(double f0, double f, double elapsed);

struct DriveResult {
  int exit_code = kExitOk;
  std::string written_to;
  long long steps = 0;     // of this loop
  double wall_time = 0.0;  // s, of this loop
  double particle_steps_per_second = 0.0;
  RunCost cost;                  // carried + this loop: what the output records
  int periodic_checkpoints = 0;  // written to interrupted_path by this loop
};

// Throws InputError for bad input and std::runtime_error("watchdog: ...") when unstable (after
// writing the post-mortem file).
DriveResult drive(Simulation& sim, const DriveOptions& options);

// Installs the SIGINT/SIGTERM/SIGUSR1 handlers that make drive() checkpoint at the next step
// boundary. Executables call it first thing, so a signal during set-up is not lost either.
void install_checkpoint_signals();

// Steps of `duration` at dt, rounded up: throws InputError naming `what` when dt is not positive
// and finite or the count exceeds kMaxSteps (a dt of 0 from vanishing radii, say).
inline constexpr double kMaxSteps = 1e12;
long long checked_step_count(double duration, double dt, const std::string& what);

// The step at which --until T stops a run now at (step, time) with this dt, at most end_step
// (T beyond the end: end_step). until must be finite and >= 0 (check_run_options).
long long until_step(double until, long long step, double time, double dt, long long end_step);

// Throws InputError for an --until that is not a finite time >= 0 (when given) or a
// --checkpoint-minutes that is not finite.
void check_run_options(bool until_given, double until, double checkpoint_minutes);

// "runs/x/bending.h5" -> "runs/x/bending.<suffix>.h5"
std::string sibling_path(const std::string& out, const std::string& suffix);

// Removes an output file and its ParaView sidecar <path>.xdmf (either may be absent).
void remove_output(const std::string& path);

}  // namespace granbeam
