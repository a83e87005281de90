#pragma once
// Stops a run whose state became non-finite or whose grains move implausibly fast (an explicit
// integrator that lost stability): names the first bad particle or membrane vertex and quantity.
#include <optional>
#include <string>

#include "sim/core/state.hpp"

namespace granbeam {

// Returns a one-line description of the first problem, or nullopt when the state is sane.
std::optional<std::string> find_unstable(const State& s, double max_speed);

}  // namespace granbeam
