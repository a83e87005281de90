#pragma once
// Radial pair correlation, two definitions (docs/physics.md, "Analysis definitions";
// docs/analysis.md): the paper's, which counts grains whose bodies intersect a sphere about each
// grain, and the centre-shell g(r) in a bounded (cuboid) domain, normalised by random-point pair
// counts so that g -> 1 at large r despite the open boundary.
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

// The paper's definition: g(r) = < n_i(r) / (4 pi (r / r_mean)^2) >_i, n_i(r) the number of
// grains j != i whose body intersects the sphere of radius r about the centre of i
// (| |x_j - x_i| - r | < R_j), r_mean the mean radius, evaluated at the bin centres
// r_b = (b + 1/2) r_max / bins and averaged over the grains i with centre[i] != 0 (all grains when
// `centre` is empty). No boundary correction (the paper has none).
struct PaperPairCorrelation {
  std::vector<double> r;       // m, bin centres
  std::vector<double> g;       // <n_i(r)> / (4 pi (r / r_mean)^2)
  std::vector<double> n_mean;  // <n_i(r)>: grains cut by the sphere, mean over the centres
  double r_mean = 0.0;         // m
  std::size_t centres = 0;     // grains averaged over
};
PaperPairCorrelation paper_pair_correlation(const std::vector<Vec3>& points,
                                            const std::vector<double>& radius, double r_max,
                                            int bins, const std::vector<std::uint8_t>& centre = {});

}  // namespace granbeam::analysis
