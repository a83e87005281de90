// granbeam-run: runs any scene file (validation cases, benchmarks, custom experiments).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sim/core/error.hpp"
#include "sim/core/scene.hpp"
#include "sim/io/trajectory_writer.hpp"

using namespace granbeam;

namespace {

std::string join_args(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{"granbeam-run: run a DEM scene (docs/scene-format.md) and write H5MD output"};
  std::string config_path, out_path, log_level = "info";
  int threads = 1;
  std::vector<std::string> sets;
  app.add_option("--config", config_path, "scene TOML file")->required();
  app.add_option("--out", out_path, "output HDF5 (H5MD) file")->required();
  app.add_option("--threads", threads, "OpenMP threads (results are identical for any count)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--set", sets, "override a scene key: --set run.duration=0.01 (repeatable)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; any other command-line error is bad input (exit 2), like a bad config.
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S] %v");
  omp_set_num_threads(threads);

  Scene scene = load_scene_file(config_path, sets);
  Simulation& sim = *scene.simulation;
  const RunSettings& rs = scene.run;
  sim.initialize(rs.dt, rs.dt_override);
  const double dt = sim.state().dt;
  const auto& choice = sim.time_step();
  spdlog::info("{}: {} particles, effects: {}", config_path, sim.state().particles.size(),
               fmt::join(scene.effect_names, ", "));
  spdlog::info("dt = {:.6g} s ({}; limiting: {}: {})", dt, choice.automatic ? "auto" : "user",
               choice.limiting.effect, choice.limiting.reason);

  const long long total_steps =
      rs.bench ? rs.bench_warmup_steps + rs.bench_timed_steps
               : static_cast<long long>(std::ceil(rs.duration / dt - 1e-9));
  const long long output_every =
      rs.output_interval > 0.0 ? std::max(1LL, std::llround(rs.output_interval / dt)) : total_steps;

  OutputOptions oo;
  oo.resolved_config = scene.resolved_toml;
  oo.config_source = config_path;
  oo.effects = scene.effect_names;
  oo.forces = rs.output_forces;
  for (const auto& n : scene.effect_names) oo.radius_changes |= n == "radius_growth";
  TrajectoryWriter writer(out_path, sim, oo);
  Provenance prov = start_provenance(scene.resolved_toml, join_args(argc, argv), threads);
  writer.write_frame(sim);

  const auto t0 = std::chrono::steady_clock::now();
  auto last_log = t0;
  auto timed_start = t0;
  const bool tty = isatty(fileno(stderr));
  const double n = static_cast<double>(sim.state().particles.size());
  for (long long s = 1; s <= total_steps; ++s) {
    if (rs.bench && s == rs.bench_warmup_steps + 1) timed_start = std::chrono::steady_clock::now();
    sim.step();
    if (s % output_every == 0 || s == total_steps) writer.write_frame(sim);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_log > std::chrono::seconds(tty ? 1 : 10)) {
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(s) / el;
      const std::string line =
          fmt::format("t = {:.4g} s, step {}/{}, {:.3g} steps/s, ETA {:.0f} s", sim.state().time,
                      s, total_steps, rate, static_cast<double>(total_steps - s) / rate);
      if (tty) std::fprintf(stderr, "\r%s   ", line.c_str());
      else spdlog::info("{}", line);
      last_log = now;
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const auto t1 = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t1 - t0).count();
  prov.wall_time = wall;
  prov.steps = total_steps;
  prov.particle_steps_per_second = n * static_cast<double>(total_steps) / wall;
  if (rs.bench) {
    const double timed = std::chrono::duration<double>(t1 - timed_start).count();
    const double rate = n * static_cast<double>(rs.bench_timed_steps) / timed;
    prov.particle_steps_per_second = rate;
    std::printf("bench: %lld timed steps of %.0f particles on %d thread(s) in %.3f s\n",
                static_cast<long long>(rs.bench_timed_steps), n, threads, timed);
    std::printf("particle-steps/s: %.6g\n", rate);
  }
  finish_provenance(prov);
  writer.finish(prov);
  spdlog::info("wrote {} ({} frames, {} steps, {:.3g} s wall, {:.3g} particle-steps/s, {} "
               "neighbour builds)",
               out_path, writer.frames(), total_steps, wall, prov.particle_steps_per_second,
               sim.neighbor_builds());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granbeam-run: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granbeam-run: error: %s\n", e.what());
    return 1;
  }
}
