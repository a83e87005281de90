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

namespace {

// The step loop of drive(): the run's output file, provenance and clocks, and what the loop
// does between steps (watchdog, end criterion, frames, periodic checkpoints, signals, progress
// log), one method each.
class Driver {
 public:
  Driver(Simulation& sim, const DriveOptions& o)
      : sim_(sim),
        o_(o),
        t0_(std::chrono::steady_clock::now()),
        cpu0_(process_cpu_seconds()),
        writer_(o.out_path, sim, o.output),
        prov_(start_provenance(o.output.resolved_config, o.command_line, o.threads)) {
    frame();
    install_checkpoint_signals();  // a signal received during set-up stays pending
    first_step_ = sim_.state().step;
    interrupted_ = o_.interrupted_path.empty() ? sibling_path(o_.out_path, "interrupted")
                                               : o_.interrupted_path;
    last_checkpoint_ = t0_;
    last_log_ = t0_;
    timed_start_ = t0_;
    last_good_ = sim_.state();
    meta_.stage = o_.output.stage;
    r_.written_to = o_.out_path;
    tty_ = isatty(fileno(stderr));
    n_ = static_cast<double>(sim_.state().particles.size());
  }

  DriveResult run() {
    // The loop below reads the state only every so often (watchdog, criteria, frames): the
    // second half kick of a step waits for the next step's pass unless something looks at the
    // state.
    struct DeferredKicks {
      Simulation& sim;
      explicit DeferredKicks(Simulation& s) : sim(s) { sim.set_deferred_kicks(true); }
      ~DeferredKicks() { sim.set_deferred_kicks(false); }
    } deferred(sim_);
    while (sim_.step_count() < o_.stop_step && !stage_done_) {
      if (o_.bench && sim_.step_count() == o_.bench_warmup_steps)
        timed_start_ = std::chrono::steady_clock::now();
      if (o_.before_step) o_.before_step(sim_);
      sim_.step();
      const long long s = sim_.step_count();
      const bool on_grid = (s - o_.frame_origin) % o_.output_every == 0;
      if (s % o_.watchdog_interval == 0 || s == o_.stop_step) watch();
      if (o_.finished && (s % o_.check_interval == 0 || s == o_.stop_step))
        stage_done_ = o_.finished(sim_);
      if (on_grid || s == o_.stop_step || stage_done_) frame();
      if (o_.checkpoint_minutes > 0.0 && on_grid && !pending_signal() && s < o_.stop_step &&
          !stage_done_ &&
          std::chrono::steady_clock::now() - last_checkpoint_ >=
              std::chrono::duration<double>(60.0 * o_.checkpoint_minutes))
        periodic_checkpoint(s);
      if (pending_signal()) {
        meta_.status = "interrupted";
        meta_.note = fmt::format("{} received at step {}", signal_name(pending_signal()), s);
        if (!(on_grid || s == o_.stop_step || stage_done_)) frame();
        r_.written_to = interrupted_;
        r_.exit_code = kExitInterrupted;
        break;
      }
      log_progress(s);
    }
    if (tty_) std::fprintf(stderr, "\n");
    return finish();
  }

 private:
  void frame() {
    writer_.write_frame(sim_);
    if (o_.after_frame) o_.after_frame(sim_);
  }

  // The provenance's cost fields: everything before this loop plus this loop so far.
  void record_cost() {
    prov_.wall_time = o_.carried.wall_time +
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    prov_.cpu_time = o_.carried.cpu_time + process_cpu_seconds() - cpu0_;
    prov_.steps = o_.carried.steps + sim_.state().step - first_step_;
    prov_.segments = o_.carried.segments;
  }

  // The watchdog: an unstable state ends the run with the last good state in a post-mortem file.
  void watch() {
    // Read-only looks (std::as_const): the effects keep their copies of the state.
    if (auto bad = find_unstable(std::as_const(sim_).state(), o_.max_speed)) {
      meta_.status = "postmortem";
      meta_.note = *bad;
      const std::string pm = sibling_path(o_.out_path, "postmortem");
      writer_.write_frame(sim_);
      record_cost();
      finish_provenance(prov_);
      writer_.finish(last_good_, meta_, prov_, pm);
      throw std::runtime_error(fmt::format("watchdog: {}; last good state (step {}) written to {}",
                                           *bad, last_good_.step, pm));
    }
    last_good_ = std::as_const(sim_).state();
  }

  void periodic_checkpoint(long long s) {
    // The last frame is this state: the checkpoint resumes like a signal's.
    CheckpointMeta periodic = meta_;
    periodic.status = "interrupted";
    periodic.note = fmt::format("periodic checkpoint at step {} (every {} min of wall time)", s,
                                o_.checkpoint_minutes);
    if (!o_.resumed_note.empty()) periodic.note += "; " + o_.resumed_note;
    record_cost();
    finish_provenance(prov_);
    try {
      const auto c0 = std::chrono::steady_clock::now();
      writer_.write_copy(sim_.state(), periodic, prov_, o_.before_close, interrupted_);
      ++r_.periodic_checkpoints;
      spdlog::info("{}: periodic checkpoint {} at step {} ({:.3g} s)", meta_.stage, interrupted_, s,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
    } catch (const std::exception& e) {
      // The run goes on, the previous checkpoint (if any) intact; the next try is a period on.
      spdlog::warn("{}: periodic checkpoint failed, run continues: {}", meta_.stage, e.what());
    }
    last_checkpoint_ = std::chrono::steady_clock::now();
  }

  void log_progress(long long s) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_log_ <= std::chrono::seconds(tty_ ? 1 : 10)) return;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = static_cast<double>(s - first_step_) / el;
    // A stage that ends on its criterion: the time left from its progress (from the first time
    // it was known) where there is one, else from the planned bound.
    const double f = o_.progress ? o_.progress() : std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(f) && !std::isfinite(progress_start_)) progress_start_ = f, progress_t0_ = el;
    const double eta_f = o_.stop_step == o_.end_step
                             ? progress_eta(progress_start_, f, el - progress_t0_)
                             : std::numeric_limits<double>::quiet_NaN();
    const std::string line =
        std::isfinite(eta_f)
            ? fmt::format("{}: t = {:.4g} s, step {}, {:.3g} steps/s, {} {:.4f}, ETA {:.0f} s",
                          meta_.stage, sim_.state().time, s, rate, o_.progress_what, f, eta_f)
            : fmt::format("{}: t = {:.4g} s, step {}/{}, {:.3g} steps/s, ETA {:.0f} s", meta_.stage,
                          sim_.state().time, s, o_.stop_step, rate,
                          static_cast<double>(o_.stop_step - s) / rate);
    if (tty_)
      std::fprintf(stderr, "\r%s   ", line.c_str());
    else
      spdlog::info("{}", line);
    last_log_ = now;
  }

  // The cost, the bench's timing, the status and note, and the output written.
  DriveResult finish() {
    const auto t1 = std::chrono::steady_clock::now();
    r_.wall_time = std::chrono::duration<double>(t1 - t0_).count();
    r_.steps = sim_.state().step - first_step_;
    r_.cost = {o_.carried.wall_time + r_.wall_time,
               o_.carried.cpu_time + process_cpu_seconds() - cpu0_, o_.carried.steps + r_.steps,
               o_.carried.segments};
    // Element-steps per second of wall time over the whole cost (all phases and segments).
    r_.particle_steps_per_second =
        r_.cost.wall_time > 0 ? n_ * static_cast<double>(r_.cost.steps) / r_.cost.wall_time : 0.0;
    if (o_.bench && r_.exit_code == kExitOk) {
      const double timed = std::chrono::duration<double>(t1 - timed_start_).count();
      r_.particle_steps_per_second = n_ * static_cast<double>(o_.bench_timed_steps) / timed;
      std::printf("bench: %lld timed steps of %.0f particles on %d thread(s) in %.3f s\n",
                  o_.bench_timed_steps, n_, o_.threads, timed);
      std::printf("particle-steps/s: %.6g\n", r_.particle_steps_per_second);
    }
    prov_.wall_time = r_.cost.wall_time;
    prov_.cpu_time = r_.cost.cpu_time;
    prov_.steps = r_.cost.steps;
    prov_.segments = r_.cost.segments;
    prov_.particle_steps_per_second = r_.particle_steps_per_second;
    if (meta_.note.empty() && stage_done_)
      meta_.note = fmt::format("stage finished at step {}", sim_.state().step);
    if (meta_.note.empty() && sim_.state().step < o_.end_step) {
      // Stopped short of the end: a resumable checkpoint, not a finished stage.
      meta_.status = "interrupted";
      meta_.note =
          fmt::format("stopped by --until at step {} of {}", sim_.state().step, o_.end_step);
    }
    if (!o_.resumed_note.empty()) meta_.note += (meta_.note.empty() ? "" : "; ") + o_.resumed_note;
    finish_provenance(prov_);
    if (o_.before_close) {
      try {
        o_.before_close(writer_.file());
      } catch (const InputError&) {
        throw;
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("{}: cannot write {}: {} (disk full or I/O error?)",
                                             r_.written_to, writer_.temporary_path(), e.what()));
      }
    }
    writer_.finish(sim_.state(), meta_, prov_, r_.written_to);
    spdlog::info(
        "wrote {} ({} frames, {} steps, {:.3g} s wall, {:.3g} element-steps/s, {} neighbour "
        "builds)",
        r_.written_to, writer_.frames(), r_.steps, r_.wall_time, r_.particle_steps_per_second,
        sim_.neighbor_builds());
    if (r_.exit_code == kExitInterrupted)
      std::fprintf(
          stderr,
          "%s: interrupted (%s); checkpoint written to %s; continue with --resume %s --out %s\n",
          meta_.stage.c_str(), meta_.note.c_str(), r_.written_to.c_str(), r_.written_to.c_str(),
          (o_.resume_out.empty() ? o_.out_path : o_.resume_out).c_str());
    return r_;
  }

  Simulation& sim_;
  const DriveOptions& o_;
  std::chrono::steady_clock::time_point t0_;
  double cpu0_;
  TrajectoryWriter writer_;
  Provenance prov_;
  long long first_step_ = 0;
  std::string interrupted_;
  std::chrono::steady_clock::time_point last_checkpoint_, last_log_, timed_start_;
  State last_good_;
  CheckpointMeta meta_;
  DriveResult r_;
  double progress_start_ = std::numeric_limits<double>::quiet_NaN(), progress_t0_ = 0.0;
  bool tty_ = false;
  double n_ = 0.0;
  bool stage_done_ = false;
};

}  // namespace

DriveResult drive(Simulation& sim, const DriveOptions& o) {
  // A state the watchdog would stop is bad input, not a run that became unstable.
  if (auto bad = find_unstable(std::as_const(sim).state(), o.max_speed))
    throw InputError(fmt::format("{}: the initial state is already unstable: {}",
                                 o.resumed_note.empty() ? o.output.config_source : o.resumed_note,
                                 *bad));
  // A signal received during set-up stops here, before any file is created (exit 3).
  if (o.signal_in_setup_stops) throw_if_interrupted("the set-up of the run");
  Driver driver(sim, o);
  return driver.run();
}

}  // namespace granbeam
