#pragma once
// Pairs of points closer than a cutoff, found with a uniform cell grid (the analyses' one
// neighbour search: contacts, g(r), D2min neighbourhoods, autocorrelation).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

struct PointPair {
  std::uint32_t i, j;  // i < j for pairs within one set; for two sets i indexes `a`, j indexes `b`
  double distance;     // m
};

// All unordered pairs i < j of `points` with |x_i - x_j| < cutoff.
std::vector<PointPair> pairs_within(const std::vector<Vec3>& points, double cutoff);

// All pairs (i in a, j in b) with |a_i - b_j| < cutoff.
std::vector<PointPair> cross_pairs_within(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                          double cutoff);

// Mean of 2 r over the radii (m).
double mean_diameter(const std::vector<double>& radius);

// Axis-aligned bounding box of the points (at least one: std::out_of_range otherwise).
void bounding_box(const std::vector<Vec3>& points, Vec3& lo, Vec3& hi);

}  // namespace granbeam::analysis
