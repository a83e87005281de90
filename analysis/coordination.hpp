#pragma once
#include <array>
#include <cstdint>
// Contact numbers: particle-particle contacts, rattler removal, wall contacts counted apart
// (docs/physics.md, "Analysis definitions"), and force-per-contact statistics.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

using ContactPair = std::pair<std::uint32_t, std::uint32_t>;

// Particle pairs with overlap R_i + R_j - |x_i - x_j| > 0.
std::vector<ContactPair> find_contacts(const std::vector<Vec3>& position,
                                       const std::vector<double>& radius);

struct Coordination {
  std::size_t particles = 0;
  std::size_t contacts = 0;           // particle-particle
  double z = 0.0;                     // 2 contacts / particles
  std::size_t rattlers = 0;           // removed by the iteration
  double z_without_rattlers = 0.0;    // 2 contacts among non-rattlers / non-rattlers
  std::size_t wall_contacts = 0;      // grain-wall (the wall counts passed in)
  double z_wall = 0.0;                // wall contacts / particles
  std::vector<int> contact_count;     // per particle, particle-particle only
  std::vector<std::uint8_t> rattler;  // per particle, 1 = rattler
};

// A rattler has fewer than `min_contacts` contacts (particle contacts with non-rattlers plus its
// wall contacts); removing one lowers its neighbours' counts, so the test is iterated until no
// particle changes. wall_count may be empty (no walls).
Coordination coordination(std::size_t particles, const std::vector<ContactPair>& contacts,
                          const std::vector<int>& wall_count, int min_contacts = 4);

// Wall contacts per particle with plane walls (point, inward normal): overlap R - n.(x - p) > 0.
std::vector<int> plane_contact_counts(const std::vector<Vec3>& position,
                                      const std::vector<double>& radius,
                                      const std::vector<Vec3>& plane_point,
                                      const std::vector<Vec3>& plane_normal);

// Grain-membrane contacts per particle: the membrane's triangles (vertex indices into `vertex`)
// closer to the centre than the radius, counted as the engine does (sim/membrane): each local
// minimum of the distance once (a closest point on an edge or vertex counts only when all the
// triangles sharing it agree), so a grain on a flat sheet has one contact and a grain in a corner
// of the beam one per face it touches. Closest points within 1e-9 R are the same contact.
std::vector<int> membrane_contact_counts(const std::vector<Vec3>& position,
                                         const std::vector<double>& radius,
                                         const std::vector<Vec3>& vertex,
                                         const std::vector<std::array<std::uint32_t, 3>>& triangle);

struct ContactForceStats {
  std::size_t contacts = 0;
  double mean_force = 0.0;        // <|F|>, N
  double mean_normal = 0.0;       // <F_n>, N
  double mean_tangential = 0.0;   // <|F_t|>, N
  double coulomb_fraction = 0.0;  // fraction with |F_t| >= threshold mu F_n
};

// Statistics over contacts with normal force magnitudes f_n and tangential magnitudes f_t;
// |F| = sqrt(f_n^2 + f_t^2). `threshold` = 0.95 in docs/physics.md.
ContactForceStats contact_force_stats(const std::vector<double>& f_normal,
                                      const std::vector<double>& f_tangential, double mu,
                                      double threshold = 0.95);

}  // namespace granbeam::analysis
