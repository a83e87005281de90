#include "analysis/d2min.hpp"

#include <Eigen/Dense>
#include <stdexcept>

#include "analysis/pairs.hpp"

namespace granbeam::analysis {

namespace {
Eigen::Vector3d ev(const Vec3& v) {
  return {v.x, v.y, v.z};
}
}  // namespace

D2minResult d2min(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                  double cutoff, const std::vector<int>& contact_count, int min_contacts) {
  const std::size_t n = reference.size();
  if (current.size() != n) throw std::invalid_argument("D2min: snapshots differ in particle count");
  if (!contact_count.empty() && contact_count.size() != n)
    throw std::invalid_argument("D2min: contact counts do not match the particle count");
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (const PointPair& p : pairs_within(reference, cutoff))
    adj[p.i].push_back(p.j), adj[p.j].push_back(p.i);

  D2minResult r;
  r.d2min.assign(n, 0.0);
  r.deformation.assign(n, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  r.status.assign(n, D2minStatus::ok);
  r.neighbours.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    r.neighbours[i] = static_cast<int>(adj[i].size());
    if (!contact_count.empty() && contact_count[i] < min_contacts) {
      r.status[i] = D2minStatus::few_contacts;
      ++r.excluded_few_contacts;
      continue;
    }
    Eigen::Matrix3d X = Eigen::Matrix3d::Zero(), Y = Eigen::Matrix3d::Zero();
    for (std::uint32_t j : adj[i]) {
      const Eigen::Vector3d d = ev(reference[j] - reference[i]), dp = ev(current[j] - current[i]);
      X += dp * d.transpose();
      Y += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Y, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d lam = eig.eigenvalues();
    if (adj[i].size() < 3 || !(lam(0) > 1e-10 * lam(2))) {
      r.status[i] = D2minStatus::singular;
      ++r.excluded_singular;
      continue;
    }
    const Eigen::Matrix3d J = Y.ldlt().solve(X.transpose()).transpose();  // X Y^-1, Y symmetric
    double s = 0.0;
    for (std::uint32_t j : adj[i]) {
      const Eigen::Vector3d d = ev(reference[j] - reference[i]), dp = ev(current[j] - current[i]);
      s += (dp - J * d).squaredNorm();
    }
    r.d2min[i] = s / static_cast<double>(adj[i].size());
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r.deformation[i][static_cast<std::size_t>(3 * a + b)] = J(a, b);
  }
  return r;
}

Autocorrelation autocorrelation(const std::vector<Vec3>& position, const std::vector<double>& value,
                                const std::vector<std::uint8_t>& valid, double r_max, int bins) {
  const std::size_t n = position.size();
  if (value.size() != n || valid.size() != n)
    throw std::invalid_argument("autocorrelation: positions, values and flags differ in count");
  if (!(r_max > 0.0) || bins < 1)
    throw std::invalid_argument("autocorrelation: r_max and bins must be positive");
  const auto nb = static_cast<std::size_t>(bins);
  const double dr = r_max / bins;
  // Per particle and bin: sum of D_j and partner count M.
  std::vector<double> sum(n * nb, 0.0), count(n * nb, 0.0);
  for (const PointPair& p : pairs_within(position, r_max)) {
    if (!valid[p.i] || !valid[p.j]) continue;
    const std::size_t b = std::min(nb - 1, static_cast<std::size_t>(p.distance / dr));
    sum[p.i * nb + b] += value[p.j], count[p.i * nb + b] += 1.0;
    sum[p.j * nb + b] += value[p.i], count[p.j * nb + b] += 1.0;
  }
  Autocorrelation a;
  double nvalid = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (valid[i]) a.c0 += value[i] * value[i], nvalid += 1.0;
  if (nvalid == 0.0) throw std::invalid_argument("autocorrelation: no valid values");
  a.c0 /= nvalid;
  for (std::size_t b = 0; b < nb; ++b) {
    double c = 0.0, m = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (count[i * nb + b] > 0.0) c += value[i] * sum[i * nb + b] / count[i * nb + b], m += 1.0;
    a.r.push_back((b + 0.5) * dr);
    a.c.push_back(m > 0.0 && a.c0 > 0.0 ? c / m / a.c0 : 0.0);
    a.particles.push_back(m);
  }
  return a;
}

}  // namespace granbeam::analysis
