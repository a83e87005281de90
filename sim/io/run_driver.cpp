#include "sim/io/run_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sim/core/error.hpp"
#include "sim/core/interrupt.hpp"
#include "sim/core/watchdog.hpp"
#include "sim/io/provenance.hpp"

namespace granbeam {

namespace {

extern "C" void on_signal(int sig) {
  set_pending_signal(sig);
}

}  // namespace

void install_checkpoint_signals() {
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) std::signal(sig, on_signal);
}

long long checked_step_count(double duration, double dt, const std::string& what) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError(
        fmt::format("{}: time step dt = {:.6g} s is not positive (radii or "
                    "stiffness out of range?)",
                    what, dt));
  const double steps = std::ceil(duration / dt - 1e-9);
  if (!(steps <= kMaxSteps))
    throw InputError(fmt::format("{}: {:.6g} s at dt = {:.6g} s is {:.3g} steps, more than {:.0e}",
                                 what, duration, dt, steps, kMaxSteps));
  return static_cast<long long>(std::max(0.0, steps));
}

double progress_eta(double f0, double f, double elapsed) {
  if (!(f0 >= 0.0 && f > f0 && f <= 1.0 && elapsed > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  return elapsed * (1.0 - f) / (f - f0);
}

long long until_step(double until, long long step, double time, double dt, long long end_step) {
  const double more = std::ceil((until - time) / dt - 1e-9);
  if (!(more < static_cast<double>(end_step - step))) return end_step;
  return std::max(step, step + static_cast<long long>(more));
}

void check_run_options(bool until_given, double until, double checkpoint_minutes) {
  if (until_given && !(std::isfinite(until) && until >= 0.0))
    throw InputError(fmt::format("--until {}: expected a finite simulated time >= 0 s", until));
  if (!std::isfinite(checkpoint_minutes) || checkpoint_minutes < 0.0)
    throw InputError(fmt::format(
        "--checkpoint-minutes {}: expected a finite number of minutes >= 0", checkpoint_minutes));
}

std::string sibling_path(const std::string& out, const std::string& suffix) {
  std::filesystem::path p(out);
  const std::string ext = p.has_extension() ? p.extension().string() : ".h5";
  p.replace_extension();
  return p.string() + "." + suffix + ext;
}

void remove_output(const std::string& path) {
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".xdmf");
}

DriveResult drive(Simulation& sim, const DriveOptions& o) {
  // A state the watchdog would stop is bad input, not a run that became unstable.
  if (auto bad = find_unstable(std::as_const(sim).state(), o.max_speed))
    throw InputError(fmt::format("{}: the initial state is already unstable: {}",
                                 o.resumed_note.empty() ? o.output.config_source : o.resumed_note,
                                 *bad));
  // A signal received during set-up stops here, before any file is created (exit 3).
  if (o.signal_in_setup_stops) throw_if_interrupted("the set-up of the run");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  TrajectoryWriter writer(o.out_path, sim, o.output);
  Provenance prov = start_provenance(o.output.resolved_config, o.command_line, o.threads);
  auto frame = [&] {
    writer.write_frame(sim);
    if (o.after_frame) o.after_frame(sim);
  };
  frame();
  install_checkpoint_signals();  // a signal received during set-up stays pending

  const long long first_step = sim.state().step;
  // The loop below reads the state only every so often (watchdog, criteria, frames): the second
  // half kick of a step waits for the next step's pass unless something looks at the state.
  struct DeferredKicks {
    Simulation& sim;
    explicit DeferredKicks(Simulation& s) : sim(s) { sim.set_deferred_kicks(true); }
    ~DeferredKicks() { sim.set_deferred_kicks(false); }
  } deferred(sim);
  // The provenance's cost fields: everything before this loop plus this loop so far.
  auto record_cost = [&] {
    prov.wall_time = o.carried.wall_time +
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    prov.cpu_time = o.carried.cpu_time + process_cpu_seconds() - cpu0;
    prov.steps = o.carried.steps + sim.state().step - first_step;
    prov.segments = o.carried.segments;
  };
  const std::string interrupted =
      o.interrupted_path.empty() ? sibling_path(o.out_path, "interrupted") : o.interrupted_path;
  const auto checkpoint_period = std::chrono::duration<double>(60.0 * o.checkpoint_minutes);
  auto last_checkpoint = t0;
  State last_good = sim.state();
  CheckpointMeta meta;
  meta.stage = o.output.stage;
  DriveResult r;
  r.written_to = o.out_path;
  auto last_log = t0;
  double progress_start = std::numeric_limits<double>::quiet_NaN(), progress_t0 = 0.0;
  auto timed_start = t0;
  const bool tty = isatty(fileno(stderr));
  const double n = static_cast<double>(sim.state().particles.size());
  bool stage_done = false;
  while (sim.step_count() < o.stop_step && !stage_done) {
    if (o.bench && sim.step_count() == o.bench_warmup_steps)
      timed_start = std::chrono::steady_clock::now();
    if (o.before_step) o.before_step(sim);
    sim.step();
    const long long s = sim.step_count();
    const bool on_grid = (s - o.frame_origin) % o.output_every == 0;
    if (s % o.watchdog_interval == 0 || s == o.stop_step) {
      // Read-only looks (std::as_const): the effects keep their copies of the state.
      if (auto bad = find_unstable(std::as_const(sim).state(), o.max_speed)) {
        meta.status = "postmortem";
        meta.note = *bad;
        const std::string pm = sibling_path(o.out_path, "postmortem");
        writer.write_frame(sim);
        record_cost();
        finish_provenance(prov);
        writer.finish(last_good, meta, prov, pm);
        throw std::runtime_error(fmt::format(
            "watchdog: {}; last good state (step {}) written to {}", *bad, last_good.step, pm));
      }
      last_good = std::as_const(sim).state();
    }
    if (o.finished && (s % o.check_interval == 0 || s == o.stop_step)) stage_done = o.finished(sim);
    if (on_grid || s == o.stop_step || stage_done) frame();
    if (o.checkpoint_minutes > 0.0 && on_grid && !pending_signal() && s < o.stop_step &&
        !stage_done && std::chrono::steady_clock::now() - last_checkpoint >= checkpoint_period) {
      // The last frame is this state: the checkpoint resumes like a signal's.
      CheckpointMeta periodic = meta;
      periodic.status = "interrupted";
      periodic.note = fmt::format("periodic checkpoint at step {} (every {} min of wall time)", s,
                                  o.checkpoint_minutes);
      if (!o.resumed_note.empty()) periodic.note += "; " + o.resumed_note;
      record_cost();
      finish_provenance(prov);
      try {
        const auto c0 = std::chrono::steady_clock::now();
        writer.write_copy(sim.state(), periodic, prov, o.before_close, interrupted);
        ++r.periodic_checkpoints;
        spdlog::info("{}: periodic checkpoint {} at step {} ({:.3g} s)", meta.stage, interrupted, s,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
      } catch (const std::exception& e) {
        // The run goes on, the previous checkpoint (if any) intact; the next try is a period on.
        spdlog::warn("{}: periodic checkpoint failed, run continues: {}", meta.stage, e.what());
      }
      last_checkpoint = std::chrono::steady_clock::now();
    }
    if (pending_signal()) {
      meta.status = "interrupted";
      meta.note = fmt::format("{} received at step {}", signal_name(pending_signal()), s);
      if (!(on_grid || s == o.stop_step || stage_done)) frame();
      r.written_to = interrupted;
      r.exit_code = kExitInterrupted;
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_log > std::chrono::seconds(tty ? 1 : 10)) {
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(s - first_step) / el;
      // A stage that ends on its criterion: the time left from its progress (from the first
      // time it was known) where there is one, else from the planned bound.
      const double f = o.progress ? o.progress() : std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(f) && !std::isfinite(progress_start)) progress_start = f, progress_t0 = el;
      const double eta_f = o.stop_step == o.end_step
                               ? progress_eta(progress_start, f, el - progress_t0)
                               : std::numeric_limits<double>::quiet_NaN();
      const std::string line =
          std::isfinite(eta_f)
              ? fmt::format("{}: t = {:.4g} s, step {}, {:.3g} steps/s, {} {:.4f}, ETA {:.0f} s",
                            meta.stage, sim.state().time, s, rate, o.progress_what, f, eta_f)
              : fmt::format("{}: t = {:.4g} s, step {}/{}, {:.3g} steps/s, ETA {:.0f} s",
                            meta.stage, sim.state().time, s, o.stop_step, rate,
                            static_cast<double>(o.stop_step - s) / rate);
      if (tty)
        std::fprintf(stderr, "\r%s   ", line.c_str());
      else
        spdlog::info("{}", line);
      last_log = now;
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const auto t1 = std::chrono::steady_clock::now();
  r.wall_time = std::chrono::duration<double>(t1 - t0).count();
  r.steps = sim.state().step - first_step;
  r.cost = {o.carried.wall_time + r.wall_time, o.carried.cpu_time + process_cpu_seconds() - cpu0,
            o.carried.steps + r.steps, o.carried.segments};
  // Element-steps per second of wall time over the whole cost (all phases and segments).
  r.particle_steps_per_second =
      r.cost.wall_time > 0 ? n * static_cast<double>(r.cost.steps) / r.cost.wall_time : 0.0;
  if (o.bench && r.exit_code == kExitOk) {
    const double timed = std::chrono::duration<double>(t1 - timed_start).count();
    r.particle_steps_per_second = n * static_cast<double>(o.bench_timed_steps) / timed;
    std::printf("bench: %lld timed steps of %.0f particles on %d thread(s) in %.3f s\n",
                o.bench_timed_steps, n, o.threads, timed);
    std::printf("particle-steps/s: %.6g\n", r.particle_steps_per_second);
  }
  prov.wall_time = r.cost.wall_time;
  prov.cpu_time = r.cost.cpu_time;
  prov.steps = r.cost.steps;
  prov.segments = r.cost.segments;
  prov.particle_steps_per_second = r.particle_steps_per_second;
  if (meta.note.empty() && stage_done)
    meta.note = fmt::format("stage finished at step {}", sim.state().step);
  if (meta.note.empty() && sim.state().step < o.end_step) {
    // Stopped short of the end: a resumable checkpoint, not a finished stage.
    meta.status = "interrupted";
    meta.note = fmt::format("stopped by --until at step {} of {}", sim.state().step, o.end_step);
  }
  if (!o.resumed_note.empty()) meta.note += (meta.note.empty() ? "" : "; ") + o.resumed_note;
  finish_provenance(prov);
  if (o.before_close) {
    try {
      o.before_close(writer.file());
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("{}: cannot write {}: {} (disk full or I/O error?)",
                                           r.written_to, writer.temporary_path(), e.what()));
    }
  }
  writer.finish(sim.state(), meta, prov, r.written_to);
  spdlog::info(
      "wrote {} ({} frames, {} steps, {:.3g} s wall, {:.3g} element-steps/s, {} neighbour builds)",
      r.written_to, writer.frames(), r.steps, r.wall_time, r.particle_steps_per_second,
      sim.neighbor_builds());
  if (r.exit_code == kExitInterrupted)
    std::fprintf(
        stderr,
        "%s: interrupted (%s); checkpoint written to %s; continue with --resume %s --out %s\n",
        meta.stage.c_str(), meta.note.c_str(), r.written_to.c_str(), r.written_to.c_str(),
        (o.resume_out.empty() ? o.out_path : o.resume_out).c_str());
  return r;
}

}  // namespace granbeam
