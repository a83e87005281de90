// Issue 4, item 2: the spring net is an elastic sheet with modulus E_m t and Poisson ratio 1/3.
#include <gtest/gtest.h>

#include "tests/membrane/membrane_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::membrane_test;

namespace {

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= x.size(), my /= y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}

}  // namespace

TEST(MembraneElasticity, UniaxialStretch_GivesSheetModulusEmT_AndPoissonRatioOneThird) {
  const double l = 1.0e-3, strain = 1.0e-3;
  const int nu = 24, nv = 24;
  State s;
  s.membrane = membrane_from_mesh(flat_patch(nu, nv, l), kEm, kThickness, kRhoM);
  MembraneState& m = s.membrane;
  const std::vector<Vec3> x0 = m.position;
  const double width = nu * l, height = nv * std::sqrt(3.0) / 2.0 * l;
  // Ends: x = 0 held at x = 0, x = width pulled to width (1 + strain); both free along y.
  std::vector<int> end(m.size(), 0);
  for (std::size_t v = 0; v < m.size(); ++v) {
    if (x0[v].x == 0.0) end[v] = -1;
    if (x0[v].x == width) end[v] = 1;
    if (end[v] == 1) m.position[v].x = width * (1.0 + strain);
  }
  // Static equilibrium by damped dynamics (dynamic relaxation) on the effect's forces.
  MembraneEdgeSprings springs(0.0);
  Workspace ws;
  const double dt = springs.stability_limits(s)[0].dt_max * 4.0;  // 0.8/omega_max: stable
  double residual = 0.0, f_end = 0.0;
  for (int it = 0; it < 200000; ++it) {
    std::fill(m.force.begin(), m.force.end(), Vec3{});
    springs.add_forces(s, ws);
    residual = 0.0;
    f_end = 0.0;
    for (std::size_t v = 0; v < m.size(); ++v) {
      Vec3 f = m.force[v];
      if (end[v] == 1) f_end -= f.x;  // what the grip must pull with
      if (end[v] != 0) f.x = 0.0;
      f.z = 0.0;
      residual = std::max(residual, norm(f));
      m.velocity[v] = (m.velocity[v] + f * (dt * m.inv_mass[v])) * 0.995;
      m.position[v] += m.velocity[v] * dt;
    }
    if (it > 1000 && residual < 1e-10 * f_end / nv) break;
  }
  ASSERT_LT(residual, 1e-9 * f_end / nv) << "not relaxed";
  // Strains from the displacement field of the central region (away from the grips).
  std::vector<double> xs, ux, ys, uy;
  for (std::size_t v = 0; v < m.size(); ++v) {
    if (x0[v].x < 0.3 * width || x0[v].x > 0.7 * width || x0[v].y < 0.3 * height ||
        x0[v].y > 0.7 * height)
      continue;
    xs.push_back(x0[v].x), ux.push_back(m.position[v].x - x0[v].x);
    ys.push_back(x0[v].y), uy.push_back(m.position[v].y - x0[v].y);
  }
  ASSERT_GT(xs.size(), 30u);
  const double e_xx = slope(xs, ux), e_yy = slope(ys, uy);
  const double poisson = -e_yy / e_xx;
  const double sheet_modulus = f_end / (height * e_xx);
  std::printf("sheet modulus %.6g N/m (E_m t = %.6g), Poisson ratio %.6f, e_xx %.4g\n",
              sheet_modulus, kEm * kThickness, poisson, e_xx);
  EXPECT_NEAR(sheet_modulus, kEm * kThickness, 0.02 * kEm * kThickness);
  EXPECT_NEAR(poisson, 1.0 / 3.0, 0.02 / 3.0);
}
