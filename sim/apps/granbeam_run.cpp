// granbeam-run: runs any scene file (validation cases, benchmarks, custom experiments), with
// exact restart (--until / --resume), signal checkpoints and a stability watchdog.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "sim/core/command_line.hpp"
#include "sim/core/config.hpp"
#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"
#include "sim/core/interrupt.hpp"
#include "sim/core/watchdog.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/run_driver.hpp"
#include "sim/scene/scene.hpp"

using namespace granbeam;

namespace {

std::string join_args(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

struct RunArgs {
  std::string config_path, resume_path, out_path, log_level = "info";
  int threads = 1;
  double until = -1.0, checkpoint_minutes = kDefaultCheckpointMinutes;
  bool until_given = false;
  std::vector<std::string> sets;
  std::string command_line;
};

// The command line into `a`; nullopt to go on, else the exit code (--help, a command-line error).
std::optional<int> parse_arguments(int argc, char** argv, RunArgs& a) {
  CLI::App app{"granbeam-run: run a DEM scene (docs/scene-format.md) and write H5MD output"};
  app.option_defaults()->always_capture_default();
  app.footer("Scene format (keys, units, ranges, how errors are reported): docs/scene-format.md");
  auto* config_opt = app.add_option("--config", a.config_path, "scene TOML file");
  auto* resume_opt = app.add_option("--resume", a.resume_path,
                                    "continue exactly from the checkpoint in this output file");
  config_opt->excludes(resume_opt);
  app.add_option("--out", a.out_path, "output HDF5 (H5MD) file with a restart checkpoint")
      ->required();
  app.add_option("--until", a.until,
                 "stop at this simulated time (s), before run.duration (-1: no stop)");
  app.add_option("--threads", a.threads, "OpenMP threads (results are identical for any count)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--checkpoint-minutes", a.checkpoint_minutes, kCheckpointMinutesHelp)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--set", a.sets, "override a scene key: --set run.duration=0.01 (repeatable)");
  app.add_option("--log-level", a.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  if (const std::optional<int> stop = parse_command_line(app, argc, argv, "granbeam-run", [&] {
        if (a.config_path.empty() && a.resume_path.empty())
          throw CLI::RequiredError("--config or --resume");
      }))
    return stop;
  a.until_given = app.count("--until") > 0;
  a.command_line = join_args(argc, argv);
  return std::nullopt;
}

// Arguments and files before any work: a bad one costs nothing and destroys nothing.
void check_files(const RunArgs& a) {
  check_run_options(a.until_given, a.until, a.checkpoint_minutes);
  const std::string input = a.resume_path.empty() ? a.config_path : a.resume_path;
  require_regular_input(input, a.resume_path.empty() ? "--config" : "--resume");
  check_output_path(a.out_path, {input});
  // Its checkpoints go beside it: they may replace the file resumed from, never a --config (a
  // resume checks the path too: a loop of links or a special file there is bad input).
  check_output_path(
      sibling_path(a.out_path, "interrupted"),
      a.config_path.empty() ? std::vector<std::string>{} : std::vector<std::string>{a.config_path},
      "--out's checkpoint");
}

struct StartedScene {
  Scene scene;
  std::string resumed_note;
  RunCost carried;  // a resumed run's output records the cost of every segment
};

// The config and state stored in the --resume checkpoint, continued exactly.
StartedScene resume_scene(const RunArgs& a) {
  StartedScene s;
  LoadedCheckpoint cp = read_checkpoint(a.resume_path);
  if (cp.meta.status == "complete")
    throw InputError(fmt::format(
        "{}: is a complete run (status 'complete'), nothing to resume; only interrupted, "
        "--until and post-mortem checkpoints continue",
        a.resume_path));
  // A resumed run continues the stored scene exactly; --set may only repeat its values.
  if (!a.sets.empty()) {
    Config stored = Config::from_string(cp.config_toml, cp.config_source);
    const std::string before = stored.text();
    for (const std::string& set : a.sets) {
      stored.set(set);
      if (stored.text() != before)
        throw InputError(fmt::format(
            "--set {}: changes the scene stored in {}; --resume continues it unchanged (start "
            "a new run with --config to change it)",
            set, a.resume_path));
    }
  }
  s.carried = cp.cost;
  ++s.carried.segments;
  std::string base = std::filesystem::path(cp.config_source).parent_path().string();
  s.scene = load_scene_text(cp.config_toml, cp.config_source, a.sets, base.empty() ? "." : base,
                            &cp.state);
  s.scene.simulation->initialize_from_checkpoint(cp.state.dt);
  s.resumed_note = fmt::format("resumed from {} (step {}, status {})", a.resume_path, cp.state.step,
                               cp.meta.status);
  spdlog::info("{}", s.resumed_note);
  return s;
}

// The --config scene, with --set applied.
StartedScene start_scene(const RunArgs& a) {
  StartedScene s;
  s.scene = load_scene_file(a.config_path, a.sets);
  // The files the scene names (a LAMMPS data file) are inputs too: no output may replace them.
  if (!s.scene.read_files.empty()) {
    std::vector<std::string> inputs = s.scene.read_files;
    inputs.push_back(a.config_path);
    check_output_path(a.out_path, inputs);
    check_output_path(sibling_path(a.out_path, "interrupted"), inputs, "--out's checkpoint");
    check_output_path(sibling_path(a.out_path, "postmortem"), inputs, "--out's post-mortem file");
  }
  throw_if_interrupted("the set-up of the run");
  s.scene.simulation->initialize(s.scene.run.dt, s.scene.run.dt_override);
  return s;
}

// What drive() needs: the run's step bounds, output cadence and the output's contents.
DriveOptions drive_options(const RunArgs& a, const StartedScene& s) {
  const Scene& scene = s.scene;
  const Simulation& sim = *scene.simulation;
  const RunSettings& rs = scene.run;
  const double dt = sim.state().dt;
  // Steps are counted from the start of the whole run, so a resumed run ends where one
  // uninterrupted run would.
  const long long end_step =
      rs.bench ? rs.bench_warmup_steps + rs.bench_timed_steps
               : checked_step_count(rs.duration, dt, scene.source + ": run.duration");
  long long stop_step = end_step;
  if (a.until_given) {
    if (rs.bench) throw InputError("--until cannot be combined with a [bench] scene");
    stop_step = until_step(a.until, 0, 0.0, dt, end_step);
  }
  DriveOptions o;
  o.out_path = a.out_path;
  o.command_line = a.command_line;
  o.threads = a.threads;
  o.end_step = end_step;
  o.stop_step = stop_step;
  o.output_every =
      rs.output_interval > 0.0 ? std::max(1LL, std::llround(rs.output_interval / dt)) : end_step;
  o.watchdog_interval = rs.watchdog_interval;
  o.max_speed = rs.max_speed;
  o.bench = rs.bench;
  o.bench_warmup_steps = rs.bench_warmup_steps;
  o.bench_timed_steps = rs.bench_timed_steps;
  o.resumed_note = s.resumed_note;
  o.carried = s.carried;
  o.checkpoint_minutes = rs.bench ? 0.0 : a.checkpoint_minutes;  // a copy would spoil the timing
  o.output.resolved_config = scene.resolved_toml;
  o.output.effective_config = scene.effective_config;
  o.output.config_source = scene.source;
  o.output.effects = scene.effect_names;
  o.output.forces = rs.output_forces;
  for (const auto& n : scene.effect_names) o.output.radius_changes |= n == "radius_growth";
  return o;
}

int run(int argc, char** argv) {
  RunArgs a;
  if (const auto code = parse_arguments(argc, argv, a)) return *code;
  check_files(a);
  spdlog::set_level(spdlog::level::from_str(a.log_level));
  spdlog::set_pattern("[%H:%M:%S] %v");
  omp_set_num_threads(a.threads);

  // Build the scene: from a file, or from the config and state stored in a checkpoint.
  StartedScene s = a.resume_path.empty() ? start_scene(a) : resume_scene(a);
  Simulation& sim = *s.scene.simulation;
  const auto& choice = sim.time_step();
  spdlog::info("{}: {} particles, effects: {}", s.scene.source, sim.state().particles.size(),
               fmt::join(s.scene.effect_names, ", "));
  spdlog::info(
      "dt = {:.6g} s ({}; limiting: {}: {})", sim.state().dt, choice.automatic ? "auto" : "user",
      choice.limiting.effect.empty() ? "none" : choice.limiting.effect, choice.limiting.reason);
  const DriveOptions o = drive_options(a, s);
  const std::string interrupted = sibling_path(a.out_path, "interrupted");
  std::error_code ec;
  const bool resumed_from_interrupted = !a.resume_path.empty() &&
                                        std::filesystem::exists(interrupted, ec) &&
                                        std::filesystem::equivalent(a.resume_path, interrupted, ec);
  const DriveResult result = drive(sim, o);
  // The output supersedes the periodic checkpoints this run wrote and, once the run is complete,
  // the interrupted checkpoint it resumed from.
  if (result.exit_code == kExitOk &&
      (result.periodic_checkpoints > 0 || (resumed_from_interrupted && o.stop_step == o.end_step)))
    remove_output(interrupted);
  // What each effect holds (contact history, candidate lists, buffers): absent effects hold none.
  std::size_t total = 0;
  for (const auto& e : sim.effects()) {
    const std::size_t b = e->allocated_bytes(sim.state());
    total += b;
    spdlog::info("memory: effect {} holds {} bytes", e->name(), b);
  }
  spdlog::info("memory: effects hold {} bytes in total", total);
  return result.exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  h5::skip_library_exit_handler();
  install_checkpoint_signals();
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    print_error("granbeam-run", e.what());
    return kExitBadInput;
  } catch (const SetupInterrupted& e) {
    std::fprintf(stderr, "granbeam-run: %s\n", e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::fprintf(stderr, "granbeam-run: error: %s\n", what.c_str());
    return what.rfind("watchdog:", 0) == 0 ? kExitUnstable : kExitError;
  }
}
