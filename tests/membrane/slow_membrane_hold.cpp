// Issue 4, item 7: no leakage in a long hold at 2 x 90 kPa, and the mold servo following the
// membrane while dp ramps. Labels "membrane;validation;slow" (CMakeLists.txt).
#include <gtest/gtest.h>

#include "sim/membrane/membrane_geometry.hpp"
#include "tests/common.hpp"
#include "tests/membrane/membrane_packing.hpp"

using namespace granbeam;
using namespace granbeam::membrane_test;

TEST(MembraneHold, DensePackingAt180kPa_KeepsEveryGrainInside_AndKineticEnergyDecays) {
  PackingOptions o;
  o.duration = 0.2;  // s: 4 ms ramp, then a hold of about 1.9e5 steps
  o.ramp_time = 4.0e-3;
  Scene scene = test_support::scene_from(packing_scene(o));
  Simulation& sim = test_support::start(scene);
  const State& s = sim.state();
  const long steps = static_cast<long>(std::ceil(o.duration / s.dt));
  const double v0 = enclosed_volume(s.membrane.position, s.membrane.triangles);
  double ke_max = 0.0, ke_mid = 0.0, worst_winding = 1.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k % 200 != 0 && k != steps) continue;
    const double ke = sim.kinetic_energy();
    ke_max = std::max(ke_max, ke);
    if (k >= steps / 2 && ke_mid == 0.0) ke_mid = ke;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      worst_winding = std::min(
          worst_winding,
          winding_number(s.membrane.position, s.membrane.triangles, s.particles.position[i]));
    ASSERT_GT(worst_winding, 0.5) << "a grain centre left the membrane at step " << k;
  }
  const double ke_end = sim.kinetic_energy();
  const double v1 = enclosed_volume(s.membrane.position, s.membrane.triangles);
  double vg = 0.0;
  for (double r : s.particles.radius) vg += 4.0 / 3.0 * M_PI * r * r * r;
  std::printf(
      "hold: %ld steps, dt %.3g s, KE max %.3g J, mid %.3g J, end %.3g J, min winding %.12f, "
      "V %.4g -> %.4g m^3 (grains %.4g m^3, phi %.3f)\n",
      steps, s.dt, ke_max, ke_mid, ke_end, worst_winding, v0, v1, vg, vg / v1);
  // Every grain centre is inside (winding number 1, to round-off of the solid angles).
  EXPECT_NEAR(worst_winding, 1.0, 1e-9);
  // Kinetic energy decays: the hold ends quiescent.
  EXPECT_LT(ke_end, 1e-4 * ke_max);
  EXPECT_LT(ke_end, ke_mid);
  // The packing is squeezed but not crushed: phi between random close packing of the
  // lattice's own value and the volume of the grains themselves.
  EXPECT_LT(v1, v0);
  EXPECT_GT(v1, vg);
}

TEST(MembraneMold, ServoPlanes_FollowTheShrinkingMembrane_AndKeepTheBeamCuboid) {
  PackingOptions o;
  o.mold = true;
  o.dp_target = 9.0e4;
  o.ramp_time = 0.02;
  o.duration = 0.03;
  Scene scene = test_support::scene_from(packing_scene(o));
  Simulation& sim = test_support::start(scene);
  const State& s = sim.state();
  const long steps = static_cast<long>(std::ceil(o.duration / s.dt));
  const double rv = 3.0e-4;
  double worst_gap = 0.0, worst_load_ramp = 0.0, worst_load_hold = 0.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    // From 10 ms on: the mold has closed in on the membrane, which first pulls away under dp.
    if (k % 500 != 0 || s.time < 0.01) continue;
    for (std::size_t w = 0; w < s.planes.size(); ++w) {
      const PlaneState& pl = s.planes[w];
      // The membrane's outermost vertex along -normal touches the plane (gap ~ 0).
      double extreme = std::numeric_limits<double>::infinity();
      for (const Vec3& x : s.membrane.position)
        extreme = std::min(extreme, dot(x - pl.point, pl.normal));
      worst_gap = std::max(worst_gap, std::abs(extreme - rv));
      const double err = std::abs(-dot(pl.force, pl.normal) - o.servo_force) / o.servo_force;
      if (s.time < o.ramp_time) worst_load_ramp = std::max(worst_load_ramp, err);
      if (s.time > o.ramp_time + 0.002) worst_load_hold = std::max(worst_load_hold, err);
    }
  }
  // The mold cuboid: opposite planes stay parallel (axis-aligned normals never change) and the
  // beam's extent equals the mold's inner size to within the vertex-contact overlap.
  Vec3 lo{1, 1, 1}, hi{-1, -1, -1};
  for (const Vec3& x : s.membrane.position)
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)},
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  const double mold[3] = {s.planes[1].point.x - s.planes[0].point.x - 2 * rv,
                          s.planes[3].point.y - s.planes[2].point.y - 2 * rv,
                          s.planes[5].point.z - s.planes[4].point.z - 2 * rv};
  const double beam[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  std::printf(
      "mold: worst gap %.3g m, load error ramp %.3g hold %.3g, mold %.5g %.5g %.5g, "
      "beam %.5g %.5g %.5g\n",
      worst_gap, worst_load_ramp, worst_load_hold, mold[0], mold[1], mold[2], beam[0], beam[1],
      beam[2]);
  // Contact kept on all six faces: |gap| below the overlap of one vertex sphere carrying the
  // whole servo load, (F / ((4/3) E* sqrt(r_v)))^(2/3) = 7.6e-5 m, i.e. 0.05 R with margin.
  EXPECT_LT(worst_gap, 0.05 * o.radius);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(beam[a], mold[a], 0.1 * o.radius) << a;
  // The servo holds its load within 30% while dp ramps and within 10% once it is constant.
  EXPECT_LT(worst_load_ramp, 0.3);
  EXPECT_LT(worst_load_hold, 0.1);
  // The mold moved in: the membrane shrank under the vacuum.
  EXPECT_GT(s.planes[0].point.x, -rv);
}
