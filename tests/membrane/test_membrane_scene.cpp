// Issue 4, items 3, 5 and 6 (scene side): momentum exchange between grains and a free membrane,
// the [membrane] keys, acts_on, fixed vertex regions and the membrane's time-step limit.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/common.hpp"

using namespace granbeam;

namespace {

// A free membrane (nothing fixed, no pressure, no walls) with fast grains inside.
std::string free_membrane_scene() {
  return R"(
[run]
duration = 0.004
dt = "auto"
seed = 5
[materials.grain]
youngs_modulus = 1.0e8
[materials.membrane]
youngs_modulus = 1.0e7
poisson_ratio = 0.49
friction = 1.2
[effects.contacts]
[membrane]
lo = [0.0, 0.0, 0.0]
hi = [0.016, 0.012, 0.012]
[particles.random]
count = 20
box_min = [0.0025, 0.0025, 0.0025]
box_max = [0.0135, 0.0095, 0.0095]
radius = [1.0e-3, 1.2e-3]
material = "grain"
random_speed = 2.0
)";
}

}  // namespace

TEST(MembraneScene, GrainsAndFreeMembrane_ConserveTotalMomentum_ReactionsSumToZero) {
  Scene scene = test_support::scene_from(free_membrane_scene());
  Simulation& sim = test_support::start(scene);
  const State& s = sim.state();
  auto momentum = [&](double& scale) {
    Vec3 p;
    scale = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      p += s.particles.velocity[i] * s.particles.mass[i];
      scale += s.particles.mass[i] * norm(s.particles.velocity[i]);
    }
    for (std::size_t v = 0; v < s.membrane.size(); ++v)
      p += s.membrane.velocity[v] * s.membrane.mass[v];
    return p;
  };
  double scale = 0.0;
  const Vec3 p0 = momentum(scale);
  const long steps = static_cast<long>(std::ceil(scene.run.duration / s.dt));
  double worst_residual = 0.0, membrane_force_seen = 0.0;
  std::size_t contact_steps = 0;
  for (long k = 0; k < steps; ++k) {
    sim.step();
    Vec3 sum;
    double mag = 0.0;
    for (const Vec3& f : s.particles.force) sum += f, mag += norm(f);
    for (const Vec3& f : s.membrane.force) sum += f, mag += norm(f);
    for (const Observable& o : sim.observables())
      if (o.name == "membrane/contact_count" && o.value[0] > 0) ++contact_steps;
    if (mag > 0.0) worst_residual = std::max(worst_residual, norm(sum) / mag);
    membrane_force_seen = std::max(membrane_force_seen, mag);
  }
  double scale1 = 0.0;
  const Vec3 p1 = momentum(scale1);
  std::printf(
      "free membrane: %ld steps, %zu with grain-membrane contacts, worst |sum F| / sum |F| "
      "%.3g, |dp| / p_scale %.3g\n",
      steps, contact_steps, worst_residual, norm(p1 - p0) / scale);
  EXPECT_GT(contact_steps, static_cast<std::size_t>(steps / 10));  // grains hit the membrane
  EXPECT_LT(worst_residual, 1e-13);                                // action = reaction each step
  EXPECT_LT(norm(p1 - p0), 1e-13 * static_cast<double>(steps) * scale);
}

TEST(MembraneScene, MembraneKeys_AreCheckedLikeEveryOtherKey) {
  const std::string base = free_membrane_scene();
  auto error = [&](const std::vector<std::string>& sets) {
    try {
      test_support::scene_from(base, sets);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error({"membrane.thicknes=3e-4"}).find("unknown key 'membrane.thicknes'"),
            std::string::npos);
  EXPECT_NE(error({"membrane.thickness=-1"}).find("membrane.thickness"), std::string::npos);
  EXPECT_NE(error({"membrane.material=rubber"}).find("unknown material 'rubber'"),
            std::string::npos);
  EXPECT_NE(error({"membrane.centre=[0,0,0]"}).find("either lo/hi or centre/size"),
            std::string::npos);
  EXPECT_NE(error({"membrane.edge_length=0.5"}).find("membrane.edge_length"), std::string::npos);
  EXPECT_NE(error({"membrane.fixed=[{box_min=[1,1,1], box_max=[2,2,2]}]"})
                .find("no free membrane vertex"),
            std::string::npos);
  EXPECT_NE(error({"membrane.pressure.ramp_time=1"}).find("membrane.pressure.dp_target"),
            std::string::npos);
}

TEST(MembraneScene, CentreAndSize_GiveTheSameMeshAsLoAndHi_AndDefaultEdgeIsTheMeanRadius) {
  const std::string base = free_membrane_scene();
  std::string centred = base;
  const std::string box = "lo = [0.0, 0.0, 0.0]\nhi = [0.016, 0.012, 0.012]\n";
  centred.replace(centred.find(box), box.size(),
                  "centre = [0.008, 0.006, 0.006]\nsize = [0.016, 0.012, 0.012]\n");
  Scene a = test_support::scene_from(base);
  Scene b = test_support::scene_from(centred);
  const MembraneState& ma = a.simulation->state().membrane;
  const MembraneState& mb = b.simulation->state().membrane;
  EXPECT_EQ(ma.triangles, mb.triangles);
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t v = 0; v < ma.size(); ++v)
    EXPECT_LT(norm(ma.position[v] - mb.position[v]), 1e-15);
  // Default edge length = mean grain radius: the longest axis (x) has round(L / r_mean) rows.
  double r_mean = 0.0;
  for (double r : a.simulation->state().particles.radius) r_mean += r;
  r_mean /= 20.0;
  // Rows along x carry vertices on half positions: 2 round(L / r_mean) + 1 distinct x values.
  std::vector<double> xs;
  for (const Vec3& x : ma.position) xs.push_back(x.x);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  EXPECT_EQ(static_cast<long>(xs.size()), 2 * std::lround(0.016 / r_mean) + 1);
}

TEST(MembraneScene, WallsActOnWhatTheySay_AndNoMembraneMeansNoMembraneWork) {
  const std::string base = free_membrane_scene() + R"(
[[walls.plane]]
point = [0.0, 0.0, -3.0e-4]
normal = [0.0, 0.0, 1.0]
material = "grain"
acts_on = "membrane"
)";
  Scene s = test_support::scene_from(base, {"walls.plane.0.point=[0.0, 0.0, -1.0e-4]"});
  Simulation& sim = test_support::start(s);
  // The plane overlaps the bottom-face vertices by 0.2 mm and pushes them up, no grain.
  double fz = 0.0;
  for (const Vec3& f : sim.state().membrane.force) fz += f.z;
  EXPECT_GT(fz, 0.0);
  EXPECT_NEAR(-sim.state().planes[0].force.z, fz, 1e-12 * fz);  // the wall's force is their sum
  auto error = [&](const std::string& text, const std::vector<std::string>& sets) {
    try {
      test_support::scene_from(text, sets);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(base, {"walls.plane.0.acts_on=grains"}).find("walls.plane.0.acts_on"),
            std::string::npos);
  std::string no_membrane = base;
  no_membrane.erase(no_membrane.find("[membrane]"),
                    no_membrane.find("[particles.random]") - no_membrane.find("[membrane]"));
  EXPECT_NE(error(no_membrane, {}).find("acts on the membrane but the scene has no [membrane]"),
            std::string::npos);
  // Without [membrane]: no membrane state, no membrane effect, no membrane output.
  Scene plain = test_support::scene_from(no_membrane, {"walls.plane.0.acts_on=particles"});
  EXPECT_EQ(plain.simulation->state().membrane.size(), 0u);
  EXPECT_EQ(plain.simulation->state().membrane.position.capacity(), 0u);
  for (const std::string& n : plain.effect_names)
    EXPECT_EQ(n.find("membrane"), std::string::npos) << n;
}

TEST(MembraneScene, FixedRegion_HoldsItsVerticesInPlace_AndUserDtAboveTheMembraneLimitIsRefused) {
  const std::string base = free_membrane_scene() + R"(
[[membrane.fixed]]
box_min = [-1.0, -1.0, -1.0e-9]
box_max = [0.002, 1.0, 1.0e-9]
)";
  Scene s = test_support::scene_from(base);
  Simulation& sim = test_support::start(s);
  const MembraneState& m = sim.state().membrane;
  std::vector<Vec3> x0 = m.position;
  std::size_t fixed = 0;
  for (std::size_t v = 0; v < m.size(); ++v) fixed += m.fixed[v];
  EXPECT_GT(fixed, 3u);
  for (int k = 0; k < 3000; ++k) sim.step();
  for (std::size_t v = 0; v < m.size(); ++v)
    if (m.fixed[v]) {
      EXPECT_EQ(m.position[v], x0[v]);
    }
  // Soft grains: the membrane springs bind the time step; a larger user dt is refused by name.
  const std::string soft = free_membrane_scene();
  try {
    Scene t = test_support::scene_from(soft, {"materials.grain.youngs_modulus=1e4", "run.dt=5e-6"});
    test_support::start(t);
    ADD_FAILURE() << "dt 5e-6 s accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("effect 'membrane_springs'"), std::string::npos)
        << e.what();
  }
}
