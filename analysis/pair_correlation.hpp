#pragma once
// Radial pair correlation g(r) in a bounded (cuboid) domain, normalised by random-point pair
// counts so that g -> 1 at large r despite the open boundary (docs/physics.md, docs/analysis.md).
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

struct PairCorrelationOptions {
  double r_max = 0.0;  // m, > 0
  int bins = 100;
  double random_factor = 20.0;  // random points per particle for the normalisation
  std::uint64_t seed = 1;
};

struct PairCorrelation {
  std::vector<double> r;              // m, bin centres
  std::vector<double> g;              // boundary corrected: DD N_R / (DR (N - 1))
  std::vector<double> g_error;        // one standard error (Poisson counts of DD and DR)
  std::vector<double> g_uncorrected;  // DD / (N rho 4 pi r^2 dr): no boundary correction
  std::vector<double> pairs;          // unordered particle pairs per bin
  std::size_t random_points = 0;
};

// Points are the particle centres; the domain is the box [lo, hi] in which they lie.
PairCorrelation pair_correlation(const std::vector<Vec3>& points, const Vec3& lo, const Vec3& hi,
                                 const PairCorrelationOptions& opt);

}  // namespace granbeam::analysis
