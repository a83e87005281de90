#include "analysis/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/pairs.hpp"

namespace granbeam::analysis {

std::vector<ContactPair> find_contacts(const std::vector<Vec3>& position,
                                       const std::vector<double>& radius) {
  if (position.size() != radius.size())
    throw std::invalid_argument("contacts: positions and radii differ in count");
  if (position.empty()) return {};
  const double r_max = *std::max_element(radius.begin(), radius.end());
  std::vector<ContactPair> out;
  for (const PointPair& p : pairs_within(position, 2.0 * r_max))
    if (radius[p.i] + radius[p.j] - p.distance > 0.0) out.emplace_back(p.i, p.j);
  return out;
}

Coordination coordination(std::size_t particles, const std::vector<ContactPair>& contacts,
                          const std::vector<int>& wall_count, int min_contacts) {
  if (!wall_count.empty() && wall_count.size() != particles)
    throw std::invalid_argument("coordination: wall counts do not match the particle count");
  Coordination c;
  c.particles = particles;
  c.contacts = contacts.size();
  c.contact_count.assign(particles, 0);
  std::vector<std::vector<std::uint32_t>> adj(particles);
  for (const auto& [i, j] : contacts) {
    if (i >= particles || j >= particles || i == j)
      throw std::invalid_argument("coordination: contact with an invalid particle index");
    ++c.contact_count[i], ++c.contact_count[j];
    adj[i].push_back(j), adj[j].push_back(i);
  }
  for (int w : wall_count) c.wall_contacts += static_cast<std::size_t>(w);
  // Iterated removal: a work list of particles whose count dropped.
  std::vector<int> live(particles);
  for (std::size_t k = 0; k < particles; ++k)
    live[k] = c.contact_count[k] + (wall_count.empty() ? 0 : wall_count[k]);
  c.rattler.assign(particles, 0);
  std::vector<std::uint32_t> work;
  for (std::size_t k = 0; k < particles; ++k)
    if (live[k] < min_contacts) work.push_back(static_cast<std::uint32_t>(k));
  while (!work.empty()) {
    const std::uint32_t k = work.back();
    work.pop_back();
    if (c.rattler[k]) continue;
    c.rattler[k] = 1;
    for (std::uint32_t m : adj[k])
      if (!c.rattler[m] && --live[m] < min_contacts) work.push_back(m);
  }
  std::size_t kept = 0, kept_contacts = 0;
  for (std::size_t k = 0; k < particles; ++k) c.rattlers += c.rattler[k], kept += !c.rattler[k];
  for (const auto& [i, j] : contacts) kept_contacts += !c.rattler[i] && !c.rattler[j];
  const auto np = static_cast<double>(particles);
  c.z = particles ? 2.0 * static_cast<double>(c.contacts) / np : 0.0;
  c.z_without_rattlers = kept ? 2.0 * static_cast<double>(kept_contacts) / kept : 0.0;
  c.z_wall = particles ? static_cast<double>(c.wall_contacts) / np : 0.0;
  return c;
}

std::vector<int> plane_contact_counts(const std::vector<Vec3>& position,
                                      const std::vector<double>& radius,
                                      const std::vector<Vec3>& plane_point,
                                      const std::vector<Vec3>& plane_normal) {
  std::vector<int> count(position.size(), 0);
  for (std::size_t w = 0; w < plane_point.size(); ++w) {
    const Vec3 n = normalized(plane_normal[w]);
    for (std::size_t k = 0; k < position.size(); ++k)
      if (radius[k] - dot(n, position[k] - plane_point[w]) > 0.0) ++count[k];
  }
  return count;
}

ContactForceStats contact_force_stats(const std::vector<double>& f_normal,
                                      const std::vector<double>& f_tangential, double mu,
                                      double threshold) {
  if (f_normal.size() != f_tangential.size())
    throw std::invalid_argument("contact forces: normal and tangential counts differ");
  ContactForceStats s;
  s.contacts = f_normal.size();
  if (f_normal.empty()) return s;
  std::size_t near = 0;
  for (std::size_t k = 0; k < f_normal.size(); ++k) {
    const double fn = f_normal[k], ft = std::abs(f_tangential[k]);
    s.mean_force += std::hypot(fn, ft);
    s.mean_normal += fn;
    s.mean_tangential += ft;
    near += ft >= threshold * mu * fn;
  }
  const auto n = static_cast<double>(f_normal.size());
  s.mean_force /= n, s.mean_normal /= n, s.mean_tangential /= n;
  s.coulomb_fraction = static_cast<double>(near) / n;
  return s;
}

}  // namespace granbeam::analysis
