#pragma once
// Beam stiffness E_b and ultimate strength Y_b from a stress-strain curve (physics.md,
// "Analysis definitions"; docs/analysis.md).
#include <cstddef>
#include <vector>

namespace granbeam::analysis {

struct StiffnessFit {
  double modulus = 0.0;    // E_b, Pa: slope of sigma(epsilon)
  double intercept = 0.0;  // Pa
  double modulus_stderr = 0.0;
  std::size_t points = 0;  // samples with epsilon <= epsilon_max
};

// Ordinary least squares sigma = E_b epsilon + c over the samples with epsilon <= epsilon_max.
// Throws std::invalid_argument with fewer than 2 such samples.
StiffnessFit fit_stiffness(const std::vector<double>& epsilon, const std::vector<double>& sigma,
                           double epsilon_max = 0.002);

// Gaussian filter over sample index, standard deviation `width` samples, truncated at 3 widths
// and renormalised over the samples inside the series (no padding at the ends).
std::vector<double> gaussian_smooth(const std::vector<double>& v, double width);

// Central differences dy/dx (one-sided at the ends).
std::vector<double> derivative(const std::vector<double>& x, const std::vector<double>& y);

struct StrengthResult {
  bool found = false;
  double strength = 0.0;      // Y_b, Pa: smoothed sigma at the sign change of sigma''
  double strain = 0.0;        // epsilon at the sign change
  std::size_t index = 0;      // first sample with sigma'' >= 0 after the crossing
  double filter_width = 0.0;  // samples, as used
  // The intermediate series (one value per sample), for plots and checks.
  std::vector<double> epsilon_smooth, sigma_smooth, slope, curvature;
};

// Y_b: smooth sigma and epsilon, sigma' by central differences, smooth sigma' again, sigma'';
// Y_b is the smoothed sigma where sigma'' changes sign from negative to positive for the first
// time after the initial rise, i.e. among samples with epsilon > epsilon_rise, skipping the
// 3 * width samples at either end where the truncated filter biases the curvature. The crossing
// is located by linear interpolation of sigma'' between the two samples.
StrengthResult ultimate_strength(const std::vector<double>& epsilon,
                                 const std::vector<double>& sigma, double filter_width,
                                 double epsilon_rise = 0.002);

}  // namespace granbeam::analysis
