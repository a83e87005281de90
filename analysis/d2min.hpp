#pragma once
// Non-affine displacement D2min (Falk and Langer 1998) per particle, and the spatial
// autocorrelation of D_min (docs/physics.md, "Analysis definitions"; the paper's appendix).
#include <array>
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

enum class D2minStatus : std::uint8_t { ok = 0, few_contacts = 1, singular = 2 };

struct D2minResult {
  std::vector<double> d2min;                       // m^2; 0 where excluded
  std::vector<std::array<double, 9>> deformation;  // best affine map J = X Y^-1, row-major
  std::vector<D2minStatus> status;
  std::vector<int> neighbours;
  std::size_t excluded_few_contacts = 0, excluded_singular = 0;
};

// Neighbours of i: particles within `cutoff` of i in the reference snapshot. With
// d_j = x_j - x_i (reference) and d'_j (current): X = sum d'_j (x) d_j, Y = sum d_j (x) d_j,
// J = X Y^-1 and D2min = (1/N) sum |d'_j - J d_j|^2. Excluded: particles with fewer than
// `min_contacts` contacts (contact_count, may be empty: no such test) and those whose Y is
// singular (fewer than 3 neighbours or smallest/largest eigenvalue < 1e-10).
D2minResult d2min(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                  double cutoff, const std::vector<int>& contact_count, int min_contacts = 3);

struct Autocorrelation {
  std::vector<double> r;          // m, bin centres
  std::vector<double> c;          // C(r) / C(0)
  std::vector<double> particles;  // particles i with at least one partner in the bin
  double c0 = 0.0;                // C(0) = <D_i^2>
};

// C_i(r) = (1/M) sum_j D_i D_j over the M partners j with |r_i - r_j| in the bin (r +- dr/2),
// C(r) = mean of C_i over the particles i that have partners; only entries with valid[i].
Autocorrelation autocorrelation(const std::vector<Vec3>& position, const std::vector<double>& value,
                                const std::vector<std::uint8_t>& valid, double r_max, int bins);

}  // namespace granbeam::analysis
