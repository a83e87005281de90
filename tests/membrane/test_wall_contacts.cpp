// Walls acting on membrane vertices (sim/boundaries/wall_contacts.hpp): their own vertex
// candidate lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "sim/boundaries/wall_contacts.hpp"
#include "tests/membrane/membrane_fixtures.hpp"
#include "tests/membrane/patch_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::membrane_test;

// The walls' own membrane vertex candidates (rods in the bend, mold planes in the jam): a rod
// that slides along a slowly rippling patch while pressing into it gets, at every evaluation,
// the bits of testing every vertex (a rebuild at every evaluation), although its candidates
// are rebuilt only every several evaluations. The rod's motion dominates (2.7e-5 m per
// evaluation against the ripple's < 4e-7 m): a criterion that forgot it would miss vertices.
TEST(WallVertexCandidates, OwnRebuilds_GiveTheBitsOfTestingEveryVertexAtEveryStep) {
  using Rods = WallContacts<CylinderSpec, HertzBrilliantovNormal, KruggelEmdenTangential>;
  const double skin = 0.2 * kR, r_c = 5.0e-3;
  CylinderSpec rod;
  rod.label = "rod";
  rod.radius = r_c;
  rod.acts_on.particles = false;
  rod.acts_on.membrane = true;
  rod.acts_on.membrane_material = 1;
  const double reach = r_c + rod.acts_on.vertex_radius;
  struct Setup {
    State state;
    std::unique_ptr<Rods> rods;
    Workspace ws;
  };
  Setup own, every;
  const double row = std::sqrt(3.0) / 2.0 * kL, amplitude = 0.25 * skin;
  const Vec3 start{3 * kL, 8 * row, reach + 2 * skin}, end{11 * kL, 8 * row, reach - 1e-4};
  const int n = 600;
  for (Setup* s : {&own, &every}) {
    s->state.membrane = membrane_from_mesh(flat_patch(kNu, kNv, kL), kEm, kThickness, kRhoM);
    s->state.cylinders.resize(1);
    s->state.cylinders[0].axis = {0.0, 1.0, 0.0};
    s->state.cylinders[0].point = start;
    s->state.cylinder_history.resize(1);
    s->state.dt = 1.0e-6;
    s->rods = std::make_unique<Rods>(std::vector<CylinderSpec>{rod}, materials(0.5), skin,
                                     ContactTimeStepPolicy{});
  }
  const std::vector<Vec3> flat = own.state.membrane.position;
  int touching = 0;
  for (int k = 0; k <= n; ++k) {
    const double f = static_cast<double>(k) / n;
    for (Setup* s : {&own, &every}) {
      MembraneState& m = s->state.membrane;
      s->state.cylinders[0].point = start + (end - start) * f;
      for (std::size_t v = 0; v < m.size(); ++v)  // a ripple travelling along x
        m.position[v].z = amplitude * std::sin(flat[v].x / (4 * kL) - 2.0 * f);
      std::fill(m.force.begin(), m.force.end(), Vec3{});
      if (s == &every || k == 0) s->rods->on_rebuild(s->state, s->ws);
      s->rods->add_forces(s->state, s->ws);
    }
    ASSERT_EQ(bits(own.state.cylinders[0].force), bits(every.state.cylinders[0].force)) << k;
    for (std::size_t v = 0; v < own.state.membrane.size(); ++v)
      ASSERT_EQ(bits(own.state.membrane.force[v]), bits(every.state.membrane.force[v])) << k;
    touching += norm(own.state.cylinders[0].force) > 0.0;
  }
  EXPECT_GT(touching, n / 10);  // pressed into the patch over the last part of the path
  // Motion per evaluation ~2.7e-5 m against half the skin, 2.35e-4 m: a rebuild per ~9.
  const std::size_t rebuilds = own.rods->vertex_rebuild_count();
  EXPECT_GT(rebuilds, static_cast<std::size_t>(n / 30));
  EXPECT_LT(rebuilds, static_cast<std::size_t>(n / 4));
}
