#include "sim/engine/time_step.hpp"

#include <fmt/format.h>

#include "sim/core/error.hpp"

namespace granbeam {

TimeStepChoice choose_time_step(const std::vector<StabilityLimit>& limits,
                                std::optional<double> user_dt, bool override_limit) {
  TimeStepChoice c;
  const StabilityLimit* by_auto = nullptr;
  const StabilityLimit* by_max = nullptr;
  for (const StabilityLimit& l : limits) {
    if (!by_auto || l.dt_auto < by_auto->dt_auto) by_auto = &l;
    if (!by_max || l.dt_max < by_max->dt_max) by_max = &l;
  }
  if (!user_dt) {
    if (!by_auto)
      throw InputError("run.dt = \"auto\" but no effect limits the time step: give run.dt in s");
    c.dt = by_auto->dt_auto;
    c.limiting = *by_auto;
    return c;
  }
  if (!(*user_dt > 0.0)) throw InputError(fmt::format("run.dt = {} s must be positive", *user_dt));
  c.dt = *user_dt;
  c.automatic = false;
  if (by_max) {
    c.limiting = *by_max;
    if (*user_dt > by_max->dt_max && !override_limit)
      throw InputError(
          fmt::format("run.dt = {:.4g} s exceeds the stability limit {:.4g} s of effect '{}' ({}); "
                      "lower run.dt or set run.dt_override = true",
                      *user_dt, by_max->dt_max, by_max->effect, by_max->reason));
  }
  return c;
}

}  // namespace granbeam
