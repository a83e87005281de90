#pragma once
// Per-contact force snapshots of a bending run (group /contacts/grains, written by the bend stage)
// and the force-per-contact statistics of docs/physics.md ("Analysis definitions").
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/granbeam_file.hpp"

namespace granbeam::analysis {

// /contacts/grains: S snapshots, M contact rows in all; rows of snapshot s are
// offset[s] .. offset[s+1]-1.
struct ContactSnapshots {
  double mu = 0.0;  // attribute `mu` of the group
  std::vector<std::int64_t> step, frame, offset;
  std::vector<double> time, epsilon, sigma;  // s, 1, Pa
  std::vector<std::int64_t> pair;            // [M][2]
  std::vector<double> normal_force;          // N, signed, + repulsive
  std::vector<double> tangential_force;      // N, magnitude
  std::vector<double> coulomb_ratio;         // |F_t| / (mu F_n,cap), NaN where mu F_n <= 0
  std::vector<double> normal;                // [M][3]
  std::vector<double> overlap;               // m
  std::size_t snapshots() const { return step.size(); }
};

bool has_contact_snapshots(const GranbeamFile& f);
// Throws InputError naming the file for a missing group, a missing dataset, inconsistent
// lengths or offsets that are not non-decreasing from 0 to M.
ContactSnapshots read_contact_snapshots(const GranbeamFile& f);

struct ContactForceSummary {
  std::size_t contacts = 0;
  double mean_force = 0.0;          // <|F|> = <sqrt(F_n^2 + F_t^2)>, N
  double mean_normal = 0.0;         // <F_n>, N
  double mean_tangential = 0.0;     // <|F_t|>, N
  double coulomb_fraction = 0.0;    // contacts with coulomb_ratio >= threshold / contacts
  std::size_t at_limit = 0;         // contacts with coulomb_ratio >= threshold
  std::size_t undefined_ratio = 0;  // contacts with NaN coulomb_ratio (never at the limit)
};

// Statistics over rows [begin, end) of the snapshots. A contact is at the Coulomb limit when
// |F_t| >= threshold mu F_n,cap, i.e. coulomb_ratio >= threshold; a NaN ratio (mu F_n <= 0, e.g.
// mu = 0) is not at the limit and is counted in undefined_ratio. No contacts: means are NaN.
ContactForceSummary contact_force_summary(const ContactSnapshots& c, std::size_t begin,
                                          std::size_t end, double threshold = 0.95);

}  // namespace granbeam::analysis
