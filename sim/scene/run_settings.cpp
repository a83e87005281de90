#include "sim/scene/run_settings.hpp"

#include <limits>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/core/key_rules.hpp"

namespace granbeam {

RunSettings read_run_settings(const ConfigTable& root, const std::string& source,
                              ContactTimeStepPolicy& policy) {
  auto run = root.table("run");
  if (!run) throw InputError(fmt::format("{}: missing table [run]", source));
  RunSettings rs;
  rs.duration = run->number("duration", 0.0, 0.0, 1.0e6, "s");
  rs.dt = run->number_or_auto("dt", 1.0e-12, 1.0, "s");
  rs.dt_override = run->boolean("dt_override", false);
  rs.output_interval = run->number("output_interval", 0.0, rules::kOutputInterval);
  rs.seed = static_cast<std::uint64_t>(
      run->integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  rs.output_forces = run->boolean("output_forces", false);
  rs.watchdog_interval = run->integer("watchdog_interval", 1000, 1, 1000000000);
  rs.max_speed = run->number("max_speed", 100.0, 1.0e-6, 1.0e6, "m/s");
  policy.auto_fraction = run->number("dt_factor", 0.02, rules::kDtFactor);
  policy.limit_fraction = run->number("dt_limit_factor", 0.1, 1.0e-6, 1.0, "-");
  if (policy.auto_fraction > policy.limit_fraction)
    run->problem("dt_factor",
                 fmt::format("{} exceeds run.dt_limit_factor = {}", policy.auto_fraction,
                             policy.limit_fraction),
                 {"run.dt_limit_factor"});
  if (auto b = root.table("bench")) {
    rs.bench = true;
    rs.bench_warmup_steps = b->integer("warmup_steps", 1000, 0, 1000000000);
    rs.bench_timed_steps = b->integer("timed_steps", 20000, 1, 1000000000);
  }
  if (!rs.bench && !(rs.duration > 0.0))
    run->problem("duration", "missing or zero (simulated time in s)");
  return rs;
}

double read_neighbor_skin(const ConfigTable& root, const ParticleArrays& particles) {
  double r_mean = 0.0;
  for (double r : particles.radius) r_mean += r;
  r_mean /= static_cast<double>(particles.size());
  return root.table("run")->number("neighbor_skin", 0.2 * r_mean, 0.0, 1.0, "m");
}

}  // namespace granbeam
