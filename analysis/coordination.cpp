#include "analysis/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/pairs.hpp"
#include "sim/membrane/membrane_geometry.hpp"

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

std::vector<int> membrane_contact_counts(
    const std::vector<Vec3>& position, const std::vector<double>& radius,
    const std::vector<Vec3>& vertex, const std::vector<std::array<std::uint32_t, 3>>& triangle) {
  std::vector<int> count(position.size(), 0);
  if (triangle.empty()) return count;
  // Triangles around each vertex (fans) and across each edge; the longest edge bounds which
  // triangles can touch a grain (centre within R + edge of the triangle's first vertex).
  std::vector<std::vector<std::uint32_t>> fan(vertex.size());
  double edge = 0.0;
  for (std::uint32_t t = 0; t < triangle.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (triangle[t][k] >= vertex.size())
        throw std::invalid_argument("membrane triangle: vertex index out of range");
      fan[triangle[t][k]].push_back(t);
      edge = std::max(edge, norm(vertex[triangle[t][k]] - vertex[triangle[t][(k + 1) % 3]]));
    }
  auto closest = [&](const Vec3& x, std::uint32_t t) {
    return closest_point_on_triangle(x, vertex[triangle[t][0]], vertex[triangle[t][1]],
                                     vertex[triangle[t][2]]);
  };
  std::vector<Vec3> hits;
  for (std::size_t i = 0; i < position.size(); ++i) {
    const Vec3& x = position[i];
    const double r = radius[i], reach = r + edge, tol2 = 1e-18 * r * r;
    hits.clear();
    for (std::uint32_t t = 0; t < triangle.size(); ++t) {
      if (norm2(vertex[triangle[t][0]] - x) > reach * reach) continue;
      const TrianglePoint q = closest(x, t);
      if (norm2(x - q.point) >= r * r) continue;
      // A closest point on an edge or a vertex is a local minimum of the distance only when
      // every triangle sharing that edge or vertex has it as its closest point too (otherwise a
      // neighbour's interior point is closer).
      const int zeros = (q.w[0] == 0.0) + (q.w[1] == 0.0) + (q.w[2] == 0.0);
      bool valid = true;
      if (zeros >= 1) {
        std::vector<std::uint32_t> corners;
        for (int k = 0; k < 3; ++k)
          if (q.w[k] != 0.0) corners.push_back(triangle[t][k]);
        for (std::uint32_t u : fan[corners[0]]) {
          if (u == t || !valid) continue;
          bool shares = true;
          for (std::uint32_t c : corners)
            shares = shares && (triangle[u][0] == c || triangle[u][1] == c || triangle[u][2] == c);
          if (shares) valid = norm2(closest(x, u).point - q.point) <= tol2;
        }
      }
      for (const Vec3& h : hits) valid = valid && norm2(h - q.point) > tol2;
      if (valid) hits.push_back(q.point);
    }
    count[i] = static_cast<int>(hits.size());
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
