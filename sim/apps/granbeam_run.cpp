// granbeam-run: runs any scene file (validation cases, benchmarks, custom experiments), with
// exact restart (--until / --resume), signal checkpoints and a stability watchdog.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "sim/core/error.hpp"
#include "sim/core/scene.hpp"
#include "sim/core/watchdog.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/trajectory_writer.hpp"

using namespace granbeam;

namespace {

// Exit codes (docs/checkpoint-format.md, "Exit codes").
constexpr int kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitInterrupted = 3,
              kExitUnstable = 4;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

std::string join_args(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

// "runs/x/bending.h5" -> "runs/x/bending.<suffix>.h5"
std::string sibling(const std::string& out, const std::string& suffix) {
  std::filesystem::path p(out);
  const std::string ext = p.has_extension() ? p.extension().string() : ".h5";
  p.replace_extension();
  return p.string() + "." + suffix + ext;
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGUSR1: return "SIGUSR1";
    default: return "signal";
  }
}

int run(int argc, char** argv) {
  CLI::App app{"granbeam-run: run a DEM scene (docs/scene-format.md) and write H5MD output"};
  std::string config_path, resume_path, out_path, log_level = "info";
  int threads = 1;
  double until = -1.0;
  std::vector<std::string> sets;
  auto* config_opt = app.add_option("--config", config_path, "scene TOML file");
  auto* resume_opt = app.add_option("--resume", resume_path,
                                    "continue exactly from the checkpoint in this output file");
  config_opt->excludes(resume_opt);
  app.add_option("--out", out_path, "output HDF5 (H5MD) file with a restart checkpoint")->required();
  app.add_option("--until", until, "stop at this simulated time (s), before run.duration");
  app.add_option("--threads", threads, "OpenMP threads (results are identical for any count)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--set", sets, "override a scene key: --set run.duration=0.01 (repeatable)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
    if (config_path.empty() && resume_path.empty())
      throw CLI::RequiredError("--config or --resume");
  } catch (const CLI::ParseError& e) {
    // --help exits 0; any other command-line error is bad input, like a bad config.
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S] %v");
  omp_set_num_threads(threads);

  // Build the scene: from a file, or from the config and state stored in a checkpoint.
  Scene scene;
  std::string resumed_note;
  if (!resume_path.empty()) {
    LoadedCheckpoint cp = read_checkpoint(resume_path);
    std::string base = std::filesystem::path(cp.config_source).parent_path().string();
    scene = load_scene_text(cp.config_toml, cp.config_source, sets, base.empty() ? "." : base,
                            &cp.state);
    scene.simulation->initialize_from_checkpoint(cp.state.dt);
    resumed_note = fmt::format("resumed from {} (step {}, status {})", resume_path, cp.state.step,
                               cp.meta.status);
    spdlog::info("{}", resumed_note);
  } else {
    scene = load_scene_file(config_path, sets);
    scene.simulation->initialize(scene.run.dt, scene.run.dt_override);
  }
  Simulation& sim = *scene.simulation;
  const RunSettings& rs = scene.run;
  const double dt = sim.state().dt;
  const auto& choice = sim.time_step();
  spdlog::info("{}: {} particles, effects: {}", scene.source, sim.state().particles.size(),
               fmt::join(scene.effect_names, ", "));
  spdlog::info("dt = {:.6g} s ({}; limiting: {}: {})", dt, choice.automatic ? "auto" : "user",
               choice.limiting.effect.empty() ? "none" : choice.limiting.effect,
               choice.limiting.reason);

  // Steps are counted from the start of the whole run, so a resumed run ends where one
  // uninterrupted run would.
  const long long end_step =
      rs.bench ? rs.bench_warmup_steps + rs.bench_timed_steps
               : static_cast<long long>(std::ceil(rs.duration / dt - 1e-9));
  long long stop_step = end_step;
  if (until >= 0.0) {
    if (rs.bench) throw InputError("--until cannot be combined with a [bench] scene");
    stop_step = std::min(end_step, static_cast<long long>(std::ceil(until / dt - 1e-9)));
  }
  const long long output_every =
      rs.output_interval > 0.0 ? std::max(1LL, std::llround(rs.output_interval / dt)) : end_step;

  OutputOptions oo;
  oo.resolved_config = scene.resolved_toml;
  oo.effective_config = scene.effective_config;
  oo.config_source = scene.source;
  oo.effects = scene.effect_names;
  oo.forces = rs.output_forces;
  for (const auto& n : scene.effect_names) oo.radius_changes |= n == "radius_growth";
  TrajectoryWriter writer(out_path, sim, oo);
  Provenance prov = start_provenance(scene.resolved_toml, join_args(argc, argv), threads);
  writer.write_frame(sim);

  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) std::signal(sig, on_signal);
  State last_good = sim.state();
  CheckpointMeta meta;
  int exit_code = kExitOk;
  std::string written_to = out_path;

  const auto t0 = std::chrono::steady_clock::now();
  auto last_log = t0;
  auto timed_start = t0;
  const bool tty = isatty(fileno(stderr));
  const double n = static_cast<double>(sim.state().particles.size());
  const long long first_step = sim.state().step;
  while (sim.state().step < stop_step) {
    if (rs.bench && sim.state().step == rs.bench_warmup_steps)
      timed_start = std::chrono::steady_clock::now();
    sim.step();
    const long long s = sim.state().step;
    if (s % rs.watchdog_interval == 0 || s == stop_step) {
      if (auto bad = find_unstable(sim.state(), rs.max_speed)) {
        meta.status = "postmortem";
        meta.note = *bad;
        written_to = sibling(out_path, "postmortem");
        writer.write_frame(sim);
        finish_provenance(prov);
        writer.finish(last_good, meta, prov, written_to);
        throw std::runtime_error(fmt::format(
            "watchdog: {}; last good state (step {}) written to {}", *bad, last_good.step,
            written_to));
      }
      last_good = sim.state();
    }
    if (s % output_every == 0 || s == stop_step) writer.write_frame(sim);
    if (g_signal) {
      meta.status = "interrupted";
      meta.note = fmt::format("{} received at step {}", signal_name(g_signal), s);
      if (s % output_every != 0) writer.write_frame(sim);
      written_to = sibling(out_path, "interrupted");
      exit_code = kExitInterrupted;
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_log > std::chrono::seconds(tty ? 1 : 10)) {
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(s - first_step) / el;
      const std::string line =
          fmt::format("t = {:.4g} s, step {}/{}, {:.3g} steps/s, ETA {:.0f} s", sim.state().time,
                      s, stop_step, rate, static_cast<double>(stop_step - s) / rate);
      if (tty) std::fprintf(stderr, "\r%s   ", line.c_str());
      else spdlog::info("{}", line);
      last_log = now;
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const auto t1 = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t1 - t0).count();
  const long long steps_done = sim.state().step - first_step;
  prov.wall_time = wall;
  prov.steps = steps_done;
  prov.particle_steps_per_second = wall > 0 ? n * static_cast<double>(steps_done) / wall : 0.0;
  if (rs.bench && exit_code == kExitOk) {
    const double timed = std::chrono::duration<double>(t1 - timed_start).count();
    const double rate = n * static_cast<double>(rs.bench_timed_steps) / timed;
    prov.particle_steps_per_second = rate;
    std::printf("bench: %lld timed steps of %.0f particles on %d thread(s) in %.3f s\n",
                static_cast<long long>(rs.bench_timed_steps), n, threads, timed);
    std::printf("particle-steps/s: %.6g\n", rate);
  }
  if (meta.note.empty() && sim.state().step < end_step)
    meta.note = fmt::format("stopped by --until at step {} of {}", sim.state().step, end_step);
  if (!resumed_note.empty()) meta.note += (meta.note.empty() ? "" : "; ") + resumed_note;
  finish_provenance(prov);
  writer.finish(sim.state(), meta, prov, written_to);
  spdlog::info("wrote {} ({} frames, {} steps, {:.3g} s wall, {:.3g} particle-steps/s, {} "
               "neighbour builds)",
               written_to, writer.frames(), steps_done, wall, prov.particle_steps_per_second,
               sim.neighbor_builds());
  if (exit_code == kExitInterrupted)
    std::fprintf(stderr,
                 "granbeam-run: interrupted (%s); checkpoint written to %s; continue with "
                 "--resume %s --out %s\n",
                 meta.note.c_str(), written_to.c_str(), written_to.c_str(), out_path.c_str());
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granbeam-run: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::fprintf(stderr, "granbeam-run: error: %s\n", what.c_str());
    return what.rfind("watchdog:", 0) == 0 ? kExitUnstable : kExitError;
  }
}
