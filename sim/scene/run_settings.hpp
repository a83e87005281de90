#pragma once
// The scene's [run] and [bench] tables (docs/scene-format.md, "run").
#include <cstdint>
#include <optional>
#include <string>

#include "sim/contact/particle_contacts.hpp"
#include "sim/core/config.hpp"
#include "sim/core/particles.hpp"

namespace granbeam {

struct RunSettings {
  double duration = 0.0;     // s
  std::optional<double> dt;  // s; nullopt = automatic
  bool dt_override = false;
  double output_interval = 0.0;  // s; 0 = first and last frame only
  std::uint64_t seed = 1;
  bool output_forces = false;  // also write force and torque frames
  bool bench = false;          // [bench]: warm-up then timed steps instead of duration
  std::int64_t bench_warmup_steps = 0;
  std::int64_t bench_timed_steps = 0;
  std::int64_t watchdog_interval = 1000;  // steps between stability checks
  double max_speed = 100.0;               // m/s, the watchdog's limit on any grain's speed
};

// [run] (required) and [bench]; run.dt_factor and run.dt_limit_factor go into `policy`.
RunSettings read_run_settings(const ConfigTable& root, const std::string& source,
                              ContactTimeStepPolicy& policy);

// run.neighbor_skin: default a fifth of the particles' mean radius.
double read_neighbor_skin(const ConfigTable& root, const ParticleArrays& particles);

}  // namespace granbeam
