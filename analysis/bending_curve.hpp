#pragma once
// The stress-strain curve of a bending run and E_b, Y_b of its first loading branch
// (docs/analysis.md, "stress-strain"): what stress-strain, friction-fit, force-per-contact,
// d2min-windows and beam-properties read of a run's curve.
#include <cstddef>
#include <vector>

#include "analysis/granbeam_file.hpp"
#include "analysis/stress_strain.hpp"

namespace granbeam::analysis {

// filter_strain: the Y_b filter's standard deviation as a strain (docs/physics.md, "Bending:
// loading and the strength rule"); epsilon_max: the E_b fit range and start of the Y_b search.
struct CurveOptions {
  double filter_strain = 2.0e-3, epsilon_max = 0.002;
};

struct BendingCurve {
  std::vector<double> epsilon, sigma;  // the whole curve as recorded
  std::vector<double> direction;       // loading_direction (+1 loading, -1 unloading)
  std::size_t branch = 0;              // samples of the first loading branch
  StiffnessFit stiffness;              // of the first loading branch
  StrengthResult strength;             // of the first loading branch
  double yb() const;                   // Y_b, NaN when none was found
  double epsilon_y() const;            // epsilon at Y_b, NaN when none was found
};

// Samples before the first negative loading direction: a cyclic run's first loading branch (all
// samples when none is negative).
std::size_t first_loading_branch(const std::vector<double>& direction);

// E_b and Y_b of the samples before the first negative direction (empty direction: all loading):
// a cyclic run's unloading would otherwise bend the fit and turn sigma'' positive. Throws
// std::invalid_argument when the series differ in length or the branch cannot be fitted.
BendingCurve analyse_curve(std::vector<double> epsilon, std::vector<double> sigma,
                           std::vector<double> direction, const CurveOptions& o);

// The curve of a run file: /observables epsilon and sigma, and loading_direction where the run
// recorded one. Throws InputError naming the file.
BendingCurve read_bending_curve(const GranbeamFile& f, const CurveOptions& o);

// Y_b and epsilon_Y of a run's own curve for a table's notes: NaN where the file has no curve, or
// a curve without a Y_b or too short to fit (the table is still written).
void curve_strength(const GranbeamFile& f, const CurveOptions& o, double& yb, double& epsilon_y);

}  // namespace granbeam::analysis
