#pragma once
// Time-step selection from every active effect's stability limit (docs/physics.md, "Time step").
#include <optional>
#include <string>
#include <vector>

#include "sim/engine/effect.hpp"

namespace granbeam {

struct TimeStepChoice {
  double dt = 0.0;
  StabilityLimit limiting;  // the effect whose limit is smallest (auto) or binding (user)
  bool automatic = true;
};

// Auto: dt = min over effects of dt_auto. User dt: refused (InputError naming the limiting
// effect and the limit) when above the smallest dt_max, unless override_limit is set.
TimeStepChoice choose_time_step(const std::vector<StabilityLimit>& limits,
                                std::optional<double> user_dt, bool override_limit);

}  // namespace granbeam
