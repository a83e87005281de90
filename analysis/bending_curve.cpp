#include "analysis/bending_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "sim/core/error.hpp"
#include "sim/io/schema.hpp"

namespace granbeam::analysis {

double BendingCurve::yb() const {
  return strength.found ? strength.strength : std::numeric_limits<double>::quiet_NaN();
}

double BendingCurve::epsilon_y() const {
  return strength.found ? strength.strain : std::numeric_limits<double>::quiet_NaN();
}

std::size_t first_loading_branch(const std::vector<double>& direction) {
  return static_cast<std::size_t>(
      std::find_if(direction.begin(), direction.end(), [](double d) { return d < 0.0; }) -
      direction.begin());
}

BendingCurve analyse_curve(std::vector<double> epsilon, std::vector<double> sigma,
                           std::vector<double> direction, const CurveOptions& o) {
  if (direction.empty()) direction.assign(epsilon.size(), 1.0);
  if (sigma.size() != epsilon.size() || direction.size() != epsilon.size())
    throw std::invalid_argument("bending curve: epsilon, sigma and loading_direction differ");
  BendingCurve c;
  c.epsilon = std::move(epsilon), c.sigma = std::move(sigma), c.direction = std::move(direction);
  c.branch = first_loading_branch(c.direction);
  const auto end = static_cast<long>(c.branch);
  const std::vector<double> e(c.epsilon.begin(), c.epsilon.begin() + end),
      g(c.sigma.begin(), c.sigma.begin() + end);
  c.stiffness = fit_stiffness(e, g, o.epsilon_max);
  c.strength = ultimate_strength(e, g, o.filter_strain, o.epsilon_max);
  return c;
}

BendingCurve read_bending_curve(const GranbeamFile& f, const CurveOptions& o) {
  std::vector<double> epsilon = f.observable("epsilon").value, sigma = f.observable("sigma").value;
  if (epsilon.size() != sigma.size())
    throw InputError(fmt::format("{}: {} and {} differ in length", f.path(),
                                 schema::observable("epsilon"), schema::observable("sigma")));
  std::vector<double> direction;
  if (f.has_observable("loading_direction")) {
    direction = f.observable("loading_direction").value;
    if (direction.size() != epsilon.size())
      throw InputError(fmt::format("{}: {} and epsilon differ in length", f.path(),
                                   schema::observable("loading_direction")));
  }
  try {
    return analyse_curve(std::move(epsilon), std::move(sigma), std::move(direction), o);
  } catch (const std::invalid_argument& ex) {
    throw InputError(f.path() + ": " + ex.what());
  }
}

void curve_strength(const GranbeamFile& f, const CurveOptions& o, double& yb, double& epsilon_y) {
  yb = epsilon_y = std::numeric_limits<double>::quiet_NaN();
  if (!f.has_observable("epsilon") || !f.has_observable("sigma")) return;
  try {
    const BendingCurve c = read_bending_curve(f, o);
    yb = c.yb(), epsilon_y = c.epsilon_y();
  } catch (const InputError&) {
  }
}

}  // namespace granbeam::analysis
