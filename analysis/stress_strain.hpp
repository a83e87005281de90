#pragma once
// Beam stiffness E_b and ultimate strength Y_b from a stress-strain curve (docs/physics.md,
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

// A turn of sigma'' must persist over this many filter standard deviations on both sides.
inline constexpr double kPersistenceWidths = 3.0;

struct StrengthResult {
  bool found = false;
  double strength = 0.0;       // Y_b, Pa: smoothed sigma at the persistent sign change of sigma''
  double strain = 0.0;         // epsilon at the sign change
  std::size_t index = 0;       // first sample with sigma'' >= 0 after the crossing
  double filter_strain = 0.0;  // Gaussian filter sd as a strain, as asked
  double filter_width = 0.0;   // the same in samples (filter_strain / mean strain per sample)
  double persistence_strain = 0.0;  // kPersistenceWidths * filter_strain
  std::size_t wiggles = 0;          // sign changes rejected because they did not persist
  // The intermediate series (one value per sample), for plots and checks.
  std::vector<double> epsilon_smooth, sigma_smooth, slope, curvature;
};

// Y_b (docs/physics.md, "Bending: loading and the strength rule"): smooth sigma and epsilon with
// a Gaussian of standard deviation `filter_strain` in strain (converted to samples with the mean
// strain per sample of the curve, so the same width in every profile), sigma' by central
// differences, smooth sigma' again, sigma''. Y_b is the smoothed sigma where sigma'' turns from
// negative to positive after the initial rise (epsilon > epsilon_rise), skipping the 3 widths at
// either end where the truncated filter biases the curvature, and only where the turn persists:
// sigma'' was negative over at least `persist` of strain before the crossing and stays
// non-negative over at least as long after it, `persist` = kPersistenceWidths x filter_strain. A
// sign change that reverts sooner is a wiggle (counted, skipped); a crossing too close to the end
// to be confirmed is not reported. The crossing is located by linear interpolation of sigma''
// between the two samples.
StrengthResult ultimate_strength(const std::vector<double>& epsilon,
                                 const std::vector<double>& sigma, double filter_strain,
                                 double epsilon_rise = 0.002);

// The Gaussian filter width in samples for a strain width: filter_strain divided by the mean
// strain increment per sample, (epsilon.back() - epsilon.front()) / (n - 1); 0 when the curve
// has fewer than 2 samples or does not advance.
double filter_samples(const std::vector<double>& epsilon, double filter_strain);

}  // namespace granbeam::analysis
