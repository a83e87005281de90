#include "sim/stages/stage_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include "sim/core/command_line.hpp"
#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"
#include "sim/core/interrupt.hpp"
#include "sim/effects/beam_monitor.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/run_driver.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/scene/scene.hpp"
#include "sim/stages/beam_config.hpp"
#include "sim/stages/stage_output.hpp"
#include "sim/stages/stage_scenes.hpp"

namespace granbeam {

namespace {

const char* program(StageKind k) {
  switch (k) {
    case StageKind::Prepare:
      return "granbeam-prepare";
    case StageKind::Jam:
      return "granbeam-jam";
    default:
      return "granbeam-bend";
  }
}

struct Args {
  std::string config, in, out, resume, log_level = "info";
  int threads = 1;
  double until = -1.0;
  bool until_given = false;
  // Set once a first phase (prepare's growth, bend's relaxation) has written its file: a signal
  // in the next phase's set-up then checkpoints at its first step instead of stopping at once.
  bool earlier_phase_written = false;
  double checkpoint_minutes = kDefaultCheckpointMinutes;
  std::string command_line;
  int periodic_checkpoints = 0;  // written by this process, over all scenes of the stage
};

double volume_fraction(const State& s) {
  double v = 0.0;
  for (double r : s.particles.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v / enclosed_volume(s.membrane.position, s.membrane.triangles);
}

BeamMonitor* find_monitor(const Simulation& sim) {
  for (const auto& e : sim.effects())
    if (auto* m = dynamic_cast<BeamMonitor*>(e.get())) return m;
  throw InputError("the stage scene has no [effects.beam_monitor]");
}

// The grain-grain contact effect (the one that records per-contact results).
ContactReport* find_pair_contacts(const Simulation& sim) {
  for (const auto& e : sim.effects())
    if (e->name() == "contacts")
      if (auto* r = dynamic_cast<ContactReport*>(e.get())) return r;
  throw InputError("the stage scene has no grain-grain contacts");
}

// Time at which the jam's pressure ramp ends, from its stored scene.
double ramp_end(const std::string& scene_text) {
  const toml::table t = toml::parse(scene_text);
  return t["membrane"]["pressure"]["start_time"].value_or(0.0) +
         t["membrane"]["pressure"]["ramp_time"].value_or(0.0);
}

// The cyclic protocol of bend.cyclic: down to cyclic_epsilon, up until the rod force has fallen
// to cyclic_reload_force of its value at the top (or epsilon or the force to 0), down to
// epsilon_max. Each reversal is a velocity change of the rods from v to -v over reversal_ramp()
// with the loading ramp's cycloidal profile (CylinderState::change, checkpointed), started only
// once the loading ramp is over. The phase follows from the last change recorded (none: first
// loading; towards +z: unloading; towards -z: reloading), so --resume continues it exactly. A
// reversal starts early enough for the rods to come to rest about where its phase should end:
// while they slow down they cover a further (1/4 + 1/pi^2) v T (velocity_ramp_distance), which
// changes epsilon and the force by that fraction of T times their rates at full speed, estimated
// as secants: epsilon over the time the rods took at full speed for their path (half the loading
// ramp less than the time elapsed), the force's fall since the top over the rods' path since they
// came to rest there. Called at each check of the bend's criterion; returns whether the rods are
// on their last way down (the criterion may then end the bend at epsilon_max).
bool steer_cyclic_loading(State& st, const BeamMeasures& m, const BeamConfig& b,
                          const StageInfo& info) {
  const double elapsed = static_cast<double>(st.step - info.start_step) * st.dt;
  if (elapsed < b.loading_ramp_time) return false;
  const VelocityChange& last = st.cylinders[0].change;
  if (last.active_at(st.time)) return false;
  // An instantaneous reversal (reversal_ramp() = 0) takes one step.
  const double T = std::max(b.reversal_ramp(), st.dt);
  constexpr double kSlowDown = 0.25 + 1.0 / (std::numbers::pi * std::numbers::pi);
  auto reverse = [&](const char* what) {
    for (CylinderState& c : st.cylinders) c.change = {c.velocity, -c.velocity, c.force, st.time, T};
    spdlog::info(
        "bend: {} at epsilon = {:.5g} (sigma = {:.5g} Pa, F = {:.4g} N; the rods reverse over "
        "{:.4g} s)",
        what, m.epsilon, m.sigma, m.rod_force, T);
  };
  if (!last.recorded()) {
    const double full_speed_time = elapsed - 0.5 * b.loading_ramp_time;
    const double rate = full_speed_time > 0.0 ? std::max(0.0, m.epsilon / full_speed_time) : 0.0;
    if (m.epsilon + kSlowDown * T * rate >= b.cyclic_epsilon) reverse("unloading");
    return false;
  }
  if (last.to.z > 0.0) {
    double top = 0.0;
    for (const CylinderState& c : st.cylinders) top += c.change.force.z;
    // The rods came to rest at start + T/2 and have since moved up for kSlowDown T (the rest
    // of the ramp, the mirror of its slowing down) plus the time since it ended, at full speed.
    const double since_rest = kSlowDown * T + (st.time - (last.start + last.duration));
    const double rate = std::max(0.0, (top - m.rod_force) / since_rest);
    if (m.rod_force - kSlowDown * T * rate <= b.cyclic_reload_force * top || m.rod_force <= 0.0 ||
        m.epsilon <= 0.0)
      reverse("reloading");
    return false;
  }
  return true;
}

// The stage's end criterion, checked every check_interval steps; sets `done`, and `progress`
// (epsilon / epsilon_max) for a bend that loads straight to epsilon_max (logging only). It reads
// the state through the const accessor where it changes nothing (Simulation::state).
std::function<bool(Simulation&)> criterion(const StageInfo& info, const BeamConfig& b,
                                           const std::string& scene_text, bool& done,
                                           double& progress) {
  auto measures = [](const Simulation& sim) {
    return measure_beam(sim.state(), find_monitor(sim)->settings(), false);
  };
  switch (info.phase) {
    case StagePhase::PrepareGrow:
      return [&b, &done](Simulation& sim) {
        return done = volume_fraction(std::as_const(sim).state()) >= b.phi_init;
      };
    case StagePhase::Prepare:
      return [&b, &done, measures](Simulation& sim) {
        const BeamMeasures m = measures(sim);
        done = m.rms_speed < b.prepare_speed;
        if (done) {
          // The relaxed membrane encloses slightly less than the mold; one common factor (a few
          // 1e-4 in radius, logged) restores phi = phi_init before the packing is written.
          const double f = std::cbrt(b.phi_init / m.volume_fraction);
          ParticleArrays& p = sim.state().particles;
          for (std::size_t i = 0; i < p.size(); ++i) p.set_radius(i, p.radius[i] * f, b.density);
          spdlog::info(
              "prepare: relaxed (rms speed {:.3g} m/s); radii scaled by {:.6f} to phi_init",
              m.rms_speed, f);
        }
        return done;
      };
    case StagePhase::Jam: {
      const double t_ramp = ramp_end(scene_text);
      return [&b, &done, t_ramp, measures](Simulation& sim) {
        if (sim.time() < t_ramp) return false;
        const BeamMeasures m = measures(sim);
        return done = m.rms_speed < b.jam_speed && m.force_balance < b.jam_force_balance;
      };
    }
    case StagePhase::BendRelax:
      return [&b, &done, measures](Simulation& sim) {
        const BeamMeasures m = measures(sim);
        return done = m.rms_speed < b.relax_speed() && m.force_balance < b.relax_force_balance();
      };
    case StagePhase::Bend:
      break;
  }
  return [&b, &done, &progress, info, measures, warned = false](Simulation& sim) mutable {
    const BeamMeasures m = measures(sim);
    if (!b.cyclic) progress = std::clamp(m.epsilon / b.epsilon_max, 0.0, 1.0);
    if (!warned && m.inertial_number > b.inertial_number_warning) {
      spdlog::warn(
          "inertial number I = {:.3g} exceeds {:.3g}: the quasi-static assumption is at "
          "risk (lower bend.speed_up)",
          m.inertial_number, b.inertial_number_warning);
      warned = true;
    }
    if (b.cyclic && !steer_cyclic_loading(sim.state(), m, b, info)) return false;
    return done = m.epsilon >= b.epsilon_max;
  };
}

struct StageRun {
  int exit_code = kExitOk;
  bool done = false;
  double progress = std::numeric_limits<double>::quiet_NaN();
  std::string written_to;
  double wall_time = 0.0;
};

// What drive() needs for one scene of a stage: its step bounds (the stage's time limit, --until),
// output cadence and file, the output's contents; logs the scene and its time step.
DriveOptions stage_drive_options(Scene& scene, const StageInfo& info, const BeamConfig& b,
                                 const Args& a, const std::string& out,
                                 const std::string& resumed_note, const RunCost& cost) {
  Simulation& sim = *scene.simulation;
  const double dt = sim.state().dt;
  const auto& choice = sim.time_step();
  spdlog::info("{}: {} grains, {} membrane vertices, effects: {}", info.name,
               sim.state().particles.size(), sim.state().membrane.size(),
               fmt::join(scene.effect_names, ", "));
  spdlog::info("{}: dt = {:.6g} s ({}; limiting: {}: {}), run.dt_factor = {}, bend.speed_up = {}",
               info.name, dt, choice.automatic ? "auto" : "restart",
               choice.limiting.effect.empty() ? "none" : choice.limiting.effect,
               choice.limiting.reason, b.dt_factor, b.speed_up);
  checked_step_count(info.duration, dt, fmt::format("{}: stage {}", b.source, info.name));
  const long long end_step = info.end_step(dt);
  long long stop_step = end_step;
  if (a.until_given)
    stop_step = until_step(a.until, sim.state().step, sim.state().time, dt, end_step);
  const double frame = scene.run.output_interval;
  DriveOptions o;
  o.out_path = out;
  o.command_line = a.command_line;
  o.threads = a.threads;
  o.end_step = end_step;
  o.stop_step = std::max<long long>(stop_step, sim.state().step);
  o.output_every = frame > 0.0 ? std::max(1LL, std::llround(frame / dt)) : end_step;
  o.watchdog_interval = scene.run.watchdog_interval;
  o.max_speed = scene.run.max_speed;
  o.resumed_note = resumed_note;
  o.carried = cost;
  o.output.stage = info.name;
  o.output.resolved_config = scene.resolved_toml;
  o.output.effective_config = scene.effective_config;
  o.output.config_source = scene.source;
  o.output.effects = scene.effect_names;
  for (const auto& n : scene.effect_names) o.output.radius_changes |= n == "radius_growth";
  o.progress_what = "epsilon / epsilon_max";
  o.check_interval = info.phase == StagePhase::PrepareGrow ? 10 : 100;
  o.signal_in_setup_stops = !a.earlier_phase_written;
  o.frame_origin = info.start_step;
  // prepare's growth writes an intermediate file; a signal checkpoint still goes to
  // <out stem>.interrupted.h5, continued with --out <out> (docs/stages.md).
  o.interrupted_path = sibling_path(a.out, "interrupted");
  o.resume_out = a.out;
  o.checkpoint_minutes = a.checkpoint_minutes;
  return o;
}

// resumed_from: the checkpoint this scene continues (its frames and snapshots are carried over).
// cost: what the stage has cost before this scene (earlier phases and segments); on return, with
// this scene's loop added.
StageRun run_scene(Scene& scene, const StageInfo& info, const BeamConfig& b, const Args& a,
                   const std::string& out, const std::string& resumed_note,
                   const std::string& resumed_from, RunCost& cost, int& periodic_checkpoints) {
  Simulation& sim = *scene.simulation;
  DriveOptions o = stage_drive_options(scene, info, b, a, out, resumed_note, cost);
  const long long end_step = o.end_step;
  StageRun r;
  o.finished = criterion(info, b, scene.resolved_toml, r.done, r.progress);
  o.progress = [&r] { return r.progress; };

  // Resumed: the previous file's frames (and snapshots) up to the resume point replace this
  // file's first frame, so the output equals that of an uninterrupted run.
  const bool resumed = !resumed_from.empty();
  long long keep = 0;
  ContactSnapshots snaps;
  if (resumed) {
    h5::Id prev(open_granbeam_file(resumed_from));
    keep = frames_to_keep(prev, sim.state().step, o.frame_origin, o.output_every);
    snaps = read_snapshots(prev, keep);
  }
  // Bending: contact snapshots every snapshot_strain (a whole number of frames) and at the last
  // frame. Force evaluations that may end at such a frame (snapshot steps, the criterion's check
  // steps) run the recording path of the contact law.
  ContactReport* pairs = info.phase == StagePhase::Bend ? find_pair_contacts(sim) : nullptr;
  const long long snap_every = o.output_every * std::llround(b.snapshot_strain / b.output_strain);
  long long local_frame = 0;
  if (pairs) {
    o.before_step = [&, pairs](Simulation& s) {
      const long long next = s.step_count() + 1;
      pairs->set_recording((next - o.frame_origin) % snap_every == 0 ||
                           next % o.check_interval == 0 || next == o.stop_step || next == end_step);
    };
    o.after_frame = [&, pairs](const Simulation& s) {
      const long long f = local_frame++;
      if (resumed && f == 0) return;  // the previous file's frame (or an off-grid one, dropped)
      const long long step = s.state().step;
      if ((step - o.frame_origin) % snap_every != 0 && !r.done && step != end_step) return;
      const BeamMeasures m = measure_beam(s.state(), find_monitor(s)->settings(), false);
      take_snapshot(snaps, s.state(), *pairs, resumed ? keep - 1 + f : f, m.epsilon, m.sigma);
    };
  }
  std::string previous = resumed_from;
  o.before_close = [&](hid_t file) {
    if (resumed) {
      h5::Id prev(open_granbeam_file(previous));
      prepend_frames(file, prev, keep);
    }
    if (pairs) write_snapshots(file, snaps, b.mu_p);
  };
  const DriveResult d = drive(sim, o);
  cost = d.cost;
  periodic_checkpoints += d.periodic_checkpoints;
  if (resumed) rewrite_sidecar(d.written_to);
  r.exit_code = d.exit_code;
  r.written_to = d.written_to;
  r.wall_time = d.wall_time;
  if (r.exit_code == kExitOk && !r.done && sim.state().step >= end_step)
    spdlog::warn("{}: reached the stage's time limit before its end criterion", info.name);
  return r;
}

void summarize(const Simulation& sim, const StageInfo& info) {
  const std::string& stage = info.name;
  const BeamMeasures m = measure_beam(sim.state(), find_monitor(sim)->settings(), true);
  const ParticleArrays& p = sim.state().particles;
  const auto [r_lo, r_hi] = std::minmax_element(p.radius.begin(), p.radius.end());
  spdlog::info(
      "{}: N = {}, radii [{:.5g}, {:.5g}] m, phi = {:.5f}, z = {:.3f}, membrane {:.5g} x "
      "{:.5g} x {:.5g} m, packing pressure {:.4g} Pa, confining pressure {:.4g} Pa, mold "
      "pressure {:.4g} Pa",
      stage, p.size(), *r_lo, *r_hi, m.volume_fraction, m.coordination_number, m.dims[0], m.dims[1],
      m.dims[2], m.packing_pressure, confining_pressure(sim.state(), find_monitor(sim)->reports()),
      m.mold_pressure);
  if (info.phase == StagePhase::Bend)
    spdlog::info("bend: epsilon = {:.5g}, sigma = {:.5g} Pa, F = {:.5g} N, dz = {:.5g} m",
                 m.epsilon, m.sigma, m.rod_force, m.deflection);
}

// Refuses an input checkpoint from another stage or from a beam config that differs in what
// the input's state already fixed.
void check_compatible(const LoadedCheckpoint& cp, const std::string& path,
                      const std::string& expected_stage, const BeamConfig& b, StageKind kind) {
  if (cp.meta.stage != expected_stage)
    throw InputError(
        fmt::format("{}: is a '{}' checkpoint; this stage needs the output of "
                    "granbeam-{}",
                    path, cp.meta.stage, expected_stage));
  if (cp.meta.status != "complete")
    throw InputError(fmt::format(
        "{}: checkpoint status is '{}'; finish that stage first (--resume)", path, cp.meta.status));
  const StageInfo info = read_stage_info(cp.config_toml, path);
  const BeamConfig o = read_beam_config_text(info.beam_config, info.beam_source);
  auto same = [&](const char* key, double mine, double theirs) {
    if (mine != theirs)
      throw InputError(fmt::format("{}: was made with {} = {} but {} has {}: incompatible input",
                                   path, key, theirs, b.source, mine));
  };
  same("grains.count (effective)", static_cast<double>(b.particle_count()),
       static_cast<double>(o.particle_count()));
  if (cp.state.particles.size() != static_cast<std::size_t>(b.particle_count()))
    throw InputError(fmt::format("{}: holds {} grains but {} asks for {}", path,
                                 cp.state.particles.size(), b.source, b.particle_count()));
  same("beam.length", b.length, o.length);
  same("beam.height", b.height, o.height);
  same("beam.depth", b.depth, o.depth);
  same("grains.radius_min", b.radius_min, o.radius_min);
  same("grains.radius_max", b.radius_max, o.radius_max);
  same("grains.phi_init", b.phi_init, o.phi_init);
  same("membrane.edge_length (effective)", b.membrane_edge(), o.membrane_edge());
  same("membrane.vertex_radius", b.vertex_radius, o.vertex_radius);
  same("run.seed", static_cast<double>(b.seed), static_cast<double>(o.seed));
  if (kind == StageKind::Bend) {
    same("jam.dp_target", b.dp_target, o.dp_target);
    same("grains.mu_init", b.mu_init, o.mu_init);
  }
}

// The command line into `a`; nullopt to go on, else the exit code (--help, a command-line error).
std::optional<int> parse_arguments(StageKind kind, int argc, char** argv, Args& a) {
  const std::string name = program(kind);
  CLI::App app{name + ": a stage of the beam protocol (docs/stages.md, docs/beam-format.md)"};
  app.option_defaults()->always_capture_default();
  app.footer(
      "Beam format (keys, units, ranges, how errors are reported): docs/beam-format.md; "
      "stages: docs/stages.md");
  for (int i = 0; i < argc; ++i) a.command_line += (i ? " " : "") + std::string(argv[i]);
  auto* config_opt = app.add_option("--config", a.config, "beam TOML file (docs/beam-format.md)");
  CLI::Option* in_opt = nullptr;
  if (kind != StageKind::Prepare)
    in_opt = app.add_option("--in", a.in, "checkpoint of the previous stage");
  auto* resume_opt =
      app.add_option("--resume", a.resume, "continue exactly from this stage's checkpoint");
  config_opt->excludes(resume_opt);
  if (in_opt) in_opt->excludes(resume_opt);
  app.add_option("--out", a.out, "output HDF5 (H5MD) checkpoint")->required();
  app.add_option("--until", a.until,
                 "stop at this simulated time (s); continue with --resume (-1: no stop)");
  app.add_option("--threads", a.threads, "OpenMP threads (results are identical for any count)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--checkpoint-minutes", a.checkpoint_minutes, kCheckpointMinutesHelp)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", a.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  if (const std::optional<int> stop = parse_command_line(app, argc, argv, name.c_str(), [&] {
        if (a.resume.empty() && a.config.empty()) throw CLI::RequiredError("--config or --resume");
        if (a.resume.empty() && kind != StageKind::Prepare && a.in.empty())
          throw CLI::RequiredError("--in");
      }))
    return stop;
  a.until_given = app.count("--until") > 0;
  return std::nullopt;
}

// Arguments and files before any work: a bad one costs nothing and destroys nothing. Returns
// whether --resume names --out's own interrupted checkpoint (removed once the stage completes).
bool check_files(const Args& a) {
  check_run_options(a.until_given, a.until, a.checkpoint_minutes);
  std::vector<std::string> inputs;
  if (!a.resume.empty()) require_regular_input(a.resume, "--resume"), inputs.push_back(a.resume);
  if (!a.config.empty()) require_regular_input(a.config, "--config"), inputs.push_back(a.config);
  if (!a.in.empty()) require_regular_input(a.in, "--in"), inputs.push_back(a.in);
  check_output_path(a.out, inputs);
  // The files a stage writes beside --out (its checkpoints, prepare's growth and bend's
  // relaxation) must not replace an input either; a checkpoint may replace the file resumed from.
  std::vector<std::string> fixed_inputs = inputs;
  if (!a.resume.empty()) fixed_inputs.erase(fixed_inputs.begin());
  for (const char* suffix : {"interrupted", "grow", "relax"})
    check_output_path(sibling_path(a.out, suffix), fixed_inputs,
                      fmt::format("--out's {} file", suffix));
  const std::string interrupted = sibling_path(a.out, "interrupted");
  std::error_code ec;
  return !a.resume.empty() && std::filesystem::exists(interrupted, ec) &&
         std::filesystem::equivalent(a.resume, interrupted, ec);
}

// The scene a stage process starts with, and what it carries.
struct StageStart {
  Scene scene;
  StageInfo info;
  BeamConfig b;
  std::string resumed_note;
  RunCost cost;  // of every phase and segment: what the output's provenance records
};

bool phase_of_stage(StagePhase phase, StageKind kind) {
  switch (phase) {
    case StagePhase::PrepareGrow:
    case StagePhase::Prepare:
      return kind == StageKind::Prepare;
    case StagePhase::Jam:
      return kind == StageKind::Jam;
    case StagePhase::BendRelax:
    case StagePhase::Bend:
      return kind == StageKind::Bend;
  }
  return false;
}

// Continues the phase the --resume checkpoint stopped in, from its exact state.
StageStart resume_stage(StageKind kind, const Args& a) {
  StageStart s;
  LoadedCheckpoint cp = read_checkpoint(a.resume);
  if (cp.meta.status == "complete")
    throw InputError(
        fmt::format("{}: is a complete '{}' output (status 'complete'), nothing to resume; only "
                    "interrupted and --until checkpoints continue",
                    a.resume, cp.meta.stage));
  s.cost = cp.cost;
  ++s.cost.segments;
  s.info = read_stage_info(cp.config_toml, a.resume);
  if (!phase_of_stage(s.info.phase, kind))
    throw InputError(fmt::format("{}: is a '{}' checkpoint, not one of {}", a.resume, s.info.name,
                                 program(kind)));
  s.b = read_beam_config_text(s.info.beam_config, s.info.beam_source);
  s.scene = load_scene_text(cp.config_toml, cp.config_source, {}, ".", &cp.state);
  find_monitor(*s.scene.simulation)->attach(s.scene.simulation->effects());
  s.scene.simulation->initialize_from_checkpoint(cp.state.dt);
  s.resumed_note =
      fmt::format("resumed from {} (step {}, status {})", a.resume, cp.state.step, cp.meta.status);
  spdlog::info("{}", s.resumed_note);
  return s;
}

// The stage's first phase from --config (and --in, the previous stage's output).
StageStart start_stage(StageKind kind, const Args& a) {
  StageStart s;
  s.b = read_beam_config_file(a.config);
  const BeamConfig& b = s.b;
  toml::table table;
  State input;
  if (kind == StageKind::Prepare) {
    table = prepare_grow_scene(b);
    spdlog::info("prepare: {} grains, radii [{}, {}] m, growth rate g = {:.4g} 1/s (g t_c = {})",
                 b.particle_count(), b.radius_min, b.radius_max, prepare_growth_rate(b),
                 b.growth_factor);
  } else {
    LoadedCheckpoint cp = read_checkpoint(a.in);
    check_compatible(cp, a.in, kind == StageKind::Jam ? "prepare" : "jam", b, kind);
    input = std::move(cp.state);
    table = kind == StageKind::Jam ? jam_scene(b, input) : bend_relax_scene(b, input);
  }
  s.info = read_stage_info(table, b.source);
  s.scene = load_scene_table(std::move(table), b.source, ".",
                             kind == StageKind::Prepare ? nullptr : &input);
  find_monitor(*s.scene.simulation)->attach(s.scene.simulation->effects());
  throw_if_interrupted("the set-up of the stage");
  s.scene.simulation->initialize(std::nullopt, false);
  return s;
}

// The next phase's scene, from the state the first phase ended in.
void next_phase(StageStart& s, toml::table table, State& from, Args& a) {
  s.info = read_stage_info(table, s.b.source);
  s.scene = load_scene_table(std::move(table), s.b.source, ".", &from);
  find_monitor(*s.scene.simulation)->attach(s.scene.simulation->effects());
  s.resumed_note.clear();
  a.resume.clear();
  a.earlier_phase_written = true;
}

// prepare's growth to phi_init, then the scene of its relaxation at fixed radii; an exit code
// when the process ends here (--until, a signal, phi_init not reached).
std::optional<int> grow(StageStart& s, Args& a) {
  const std::string grow_out = sibling_path(a.out, "grow");
  const StageRun g = run_scene(s.scene, s.info, s.b, a, grow_out, s.resumed_note, a.resume, s.cost,
                               a.periodic_checkpoints);
  if (g.exit_code != kExitOk) return g.exit_code;
  const State& st = s.scene.simulation->state();
  if (!g.done) {
    if (a.until_given && st.time < a.until + st.dt)
      std::fprintf(stderr, "%s: stopped during growth; checkpoint %s; continue with --resume %s\n",
                   program(StageKind::Prepare), grow_out.c_str(), grow_out.c_str());
    else {
      // Known only once the growth ran: exit 2 like any bad config, no growth file left.
      remove_output(grow_out);
      throw InputError(
          fmt::format("{}: phi_init = {} not reached within the growth time "
                      "(phi = {:.4f}): the packing jammed; lower grains.phi_init",
                      s.b.source, s.b.phi_init, volume_fraction(st)));
    }
    return kExitOk;
  }
  spdlog::info("prepare: phi = {:.6f} reached at t = {:.4g} s", volume_fraction(st), st.time);
  State grown = st;
  next_phase(s, prepare_relax_scene(s.b, grown, grown.step), grown, a);
  s.scene.simulation->initialize(std::nullopt, false);
  remove_output(grow_out);
  return std::nullopt;
}

// bend's relaxation on the supports (no rods), then the scene of its loading; an exit code when
// the process ends here.
std::optional<int> relax_on_supports(StageStart& s, Args& a) {
  const std::string relax_out = sibling_path(a.out, "relax");
  const StageRun g = run_scene(s.scene, s.info, s.b, a, relax_out, s.resumed_note, a.resume, s.cost,
                               a.periodic_checkpoints);
  if (g.exit_code != kExitOk) return g.exit_code;
  State& st = s.scene.simulation->state();
  const BeamMeasures m = measure_beam(st, find_monitor(*s.scene.simulation)->settings(), false);
  if (!g.done && st.step < s.info.end_step(st.dt)) {
    // Stopped by --until: the relaxation's checkpoint is the --out asked for.
    std::filesystem::rename(relax_out, a.out);
    std::filesystem::remove(relax_out + ".xdmf");  // a.out gets its own
    rewrite_sidecar(a.out);
    std::fprintf(stderr,
                 "%s: stopped during relaxation; checkpoint %s; continue with --resume %s\n",
                 program(StageKind::Bend), a.out.c_str(), a.out.c_str());
    return kExitOk;
  }
  spdlog::info(
      "bend: relaxed on the supports at t = {:.5g} s (rms speed {:.3g} m/s, force "
      "balance {:.3g}){}",
      st.time, m.rms_speed, m.force_balance, g.done ? "" : ", at the time limit");
  State relaxed = st;
  next_phase(s, bend_scene(s.b, relaxed), relaxed, a);
  // The first bending frame is a contact snapshot: record the initial force evaluation.
  find_pair_contacts(*s.scene.simulation)->set_recording(true);
  s.scene.simulation->initialize(std::nullopt, false);
  remove_output(relax_out);
  return std::nullopt;
}

int run(StageKind kind, int argc, char** argv) {
  Args a;
  if (const auto code = parse_arguments(kind, argc, argv, a)) return *code;
  const bool resumed_from_interrupted = check_files(a);
  spdlog::set_level(spdlog::level::from_str(a.log_level));
  spdlog::set_pattern("[%H:%M:%S] %v");
  omp_set_num_threads(a.threads);

  StageStart s = a.resume.empty() ? start_stage(kind, a) : resume_stage(kind, a);
  // prepare and bend run two scenes each: growth then relaxation; relaxation then loading.
  if (s.info.phase == StagePhase::PrepareGrow)
    if (const auto code = grow(s, a)) return *code;
  if (s.info.phase == StagePhase::BendRelax)
    if (const auto code = relax_on_supports(s, a)) return *code;
  const StageRun r = run_scene(s.scene, s.info, s.b, a, a.out, s.resumed_note, a.resume, s.cost,
                               a.periodic_checkpoints);
  if (r.exit_code == kExitOk) {
    summarize(*s.scene.simulation, s.info);
    // The output supersedes the periodic checkpoints this process wrote and, once the stage is
    // complete, the interrupted checkpoint it resumed from.
    const State& st = s.scene.simulation->state();
    const bool complete = st.step >= s.info.end_step(st.dt) || r.done;
    if (a.periodic_checkpoints > 0 || (resumed_from_interrupted && complete))
      remove_output(sibling_path(a.out, "interrupted"));
  }
  return r.exit_code;
}

}  // namespace

int stage_main(StageKind kind, int argc, char** argv) {
  h5::skip_library_exit_handler();
  install_checkpoint_signals();
  const char* name = program(kind);
  try {
    return run(kind, argc, argv);
  } catch (const InputError& e) {
    print_error(name, e.what());
    return kExitBadInput;
  } catch (const SetupInterrupted& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::fprintf(stderr, "%s: error: %s\n", name, what.c_str());
    return what.rfind("watchdog:", 0) == 0 ? kExitUnstable : kExitError;
  }
}

}  // namespace granbeam
