// Effects cost nothing when absent (docs/scene-format.md, "Effects"), measured with each effect's
// allocated_bytes(): mu = 0 in every material (the engine must drop the tangential law itself),
// no membrane, no walls, and what granbeam-run reports; and, at the end, tangential = "none" and
// the effect list of a wall-less scene.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <map>
#include <regex>

#include "sim/boundaries/wall_contacts.hpp"
#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/no_tangential.hpp"
#include "sim/contact/tangential_laws.hpp"
#include "sim/io/hdf5_util.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace fs = std::filesystem;
using namespace granbeam;
using namespace granbeam::test_support;

namespace {

std::map<std::string, std::size_t> bytes_after(Scene& s, int steps) {
  Simulation& sim = start(s);
  for (int k = 0; k < steps; ++k) sim.step();
  std::map<std::string, std::size_t> b;
  for (const auto& e : sim.effects()) b[e->name()] = e->allocated_bytes(sim.state());
  return b;
}

const std::vector<std::string> kNoFriction = {
    "materials.grain.friction=0.0", "materials.membrane.friction=0.0",
    "materials.steel.friction=0.0", "interactions.0.friction=0.0"};

}  // namespace

TEST(EffectsCostNothing, ZeroFrictionEverywhere_AllocatesExactlyAsTangentialNone_NoHistory) {
  // Grains in the membrane in the servo mold, pressed for 2000 steps (contacts form with grains,
  // membrane and mold alike).
  Scene mu0 = load_validation("membrane_jamming.toml", kNoFriction);
  auto with_none = kNoFriction;
  with_none.push_back("effects.contacts.tangential=none");
  Scene none = load_validation("membrane_jamming.toml", with_none);
  Scene frictional = load_validation("membrane_jamming.toml");
  const auto b0 = bytes_after(mu0, 2000), bn = bytes_after(none, 2000),
             bf = bytes_after(frictional, 2000);
  EXPECT_EQ(b0, bn);  // every effect, byte for byte
  const State& st = mu0.simulation->state();
  EXPECT_EQ(st.pair_history.bytes(), 0u);
  EXPECT_EQ(st.membrane.contact_spring.capacity(), 0u);
  EXPECT_EQ(st.membrane.contact_point.capacity(), 0u);
  for (const auto& h : st.plane_history) EXPECT_EQ(h.bytes(), 0u);
  EXPECT_EQ(mu0.simulation->tangential_history_bytes(), 0u);
  // With friction the same run does hold history, so the checks above can fail.
  EXPECT_GT(bf.at("contacts"), b0.at("contacts"));
  EXPECT_GT(bf.at("membrane_contacts"), b0.at("membrane_contacts"));
  EXPECT_GT(frictional.simulation->state().membrane.contact_spring.size(), 0u);
}

TEST(EffectsCostNothing, NoMembraneNoWalls_NoStateNoEffectNoOutputAndRunReportsOnlyContacts) {
  Scene s = load_validation("free_granular_gas.toml", {"run.duration=1e-3"});
  const auto b = bytes_after(s, 200);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.count("contacts"), 1u);
  const State& st = s.simulation->state();
  const MembraneState& m = st.membrane;
  EXPECT_EQ(m.position.capacity() + m.velocity.capacity() + m.force.capacity() +
                m.contact_point.capacity() + m.contact_spring.capacity(),
            0u);
  EXPECT_EQ(
      m.mass.capacity() + m.inv_mass.capacity() + m.rest_length.capacity() + m.stiffness.capacity(),
      0u);
  EXPECT_EQ(m.fixed.capacity() + m.triangles.capacity() + m.edges.capacity() +
                m.contact_particle.capacity() + m.contact_triangle.capacity(),
            0u);
  EXPECT_EQ(st.planes.capacity() + st.cylinders.capacity(), 0u);
  EXPECT_EQ(st.plane_history.capacity() + st.cylinder_history.capacity(), 0u);
  // granbeam-run reports the bytes of exactly the effects present, and writes no membrane or
  // wall groups.
  const fs::path out = scratch("stability_absent.h5");
  const CommandResult r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("free_granular_gas.toml") +
                  " --out " + out.string() + " --set run.duration=1e-3");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::regex line("memory: effect ([a-z_]+) holds ([0-9]+) bytes");
  std::map<std::string, std::size_t> reported;
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), line);
       it != std::sregex_iterator(); ++it)
    reported[(*it)[1]] = std::stoull((*it)[2]);
  ASSERT_EQ(reported.size(), 1u) << r.output;
  EXPECT_GT(reported.at("contacts"), 0u);  // pair buffers of the frictional gas
  {
    h5::Id f(open_granbeam_file(out.string()));
    EXPECT_FALSE(h5::exists(f, "/particles/membrane"));
    EXPECT_FALSE(h5::exists(f, "/observables/membrane"));
    EXPECT_FALSE(h5::exists(f, "/observables/walls"));
  }
  fs::remove(out);
  fs::remove(out.string() + ".xdmf");
}

TEST(EffectsCostNothing, FrictionlessMoldOnTheMembraneOnly_PlanesHoldOnlyTheirVertexCandidates) {
  // The mold planes act on membrane vertices only and frictionlessly: no particle candidates,
  // no buffers, no tangential history, even though grains and planes coexist. What they hold
  // is what acting on the membrane needs: the vertices within reach of each plane and the
  // positions their rebuild criterion measures motion from, bounded by the membrane's size.
  Scene s = load_validation("membrane_jamming.toml");
  const auto b = bytes_after(s, 2000);
  std::size_t vertex_bytes = 0;
  for (const auto& e : s.simulation->effects()) {
    if (e->name() != "planes") continue;
    if (auto* w = dynamic_cast<
            const WallContacts<PlaneSpec, HertzBrilliantovNormal, KruggelEmdenTangential>*>(
            e.get()))
      vertex_bytes = w->vertex_candidate_bytes();
    else if (auto* f =
                 dynamic_cast<const WallContacts<PlaneSpec, HertzBrilliantovNormal, NoTangential>*>(
                     e.get()))
      vertex_bytes = f->vertex_candidate_bytes();
    else
      FAIL() << "planes: not a Hertz-Brilliantov WallContacts";
  }
  const std::size_t nv = s.simulation->state().membrane.size(),
                    nw = s.simulation->state().planes.size();
  EXPECT_GT(vertex_bytes, 0u);
  EXPECT_EQ(b.at("planes"), vertex_bytes);
  // Reference positions of vertices and planes, and per plane at most every vertex (push_back
  // capacity below twice the size).
  EXPECT_LE(vertex_bytes, 24 * (nv + nw) + 2 * 4 * nv * nw);
  EXPECT_EQ(b.at("background_damping"), 0u);
  for (const auto& h : s.simulation->state().plane_history) EXPECT_EQ(h.bytes(), 0u);
}

TEST(EffectsCostNothing,
     MembraneSpringsAndPressure_HoldOneDampingRootPerEdgeOnOneThread_TheirVertexListsOnTwo) {
  // On one thread the springs and the pressure add their forces straight to the vertices, the
  // springs holding only each edge's sqrt(m_red k_e) (one double per edge); on several they also
  // hold what adding them in parallel in a fixed order needs (VertexIncidence): each vertex's
  // edges or triangles (one entry per element vertex, plus the vertex offsets) and one force per
  // element, nothing per grain or per plane.
  std::map<std::string, std::size_t> bytes[2];
  std::size_t nv = 0, ne = 0, nt = 0;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Scene s = load_validation("membrane_jamming.toml");
    bytes[threads - 1] = bytes_after(s, 200);
    const MembraneState& m = s.simulation->state().membrane;
    nv = m.size(), ne = m.edge_count(), nt = m.triangle_count();
  }
  omp_set_num_threads(1);
  EXPECT_EQ(bytes[0].at("membrane_springs"), sizeof(double) * ne);
  EXPECT_EQ(bytes[0].at("membrane_pressure"), 0u);
  EXPECT_EQ(bytes[1].at("membrane_springs"),
            4 * (nv + 1) + 4 * 2 * ne + sizeof(Vec3) * ne + sizeof(double) * ne);
  EXPECT_EQ(bytes[1].at("membrane_pressure"), 4 * (nv + 1) + 4 * 3 * nt + sizeof(Vec3) * nt);
}

TEST(EffectsCostNothing, FrictionlessScene_AllocatesNoTangentialHistory) {
  Scene frictionless = test_support::load_validation("settling_column.toml",
                                                     {"effects.contacts.tangential=\"none\""});
  Simulation& a = test_support::start(frictionless);
  for (int k = 0; k < 200; ++k) a.step();
  EXPECT_EQ(a.tangential_history_bytes(), 0u);
  EXPECT_TRUE(a.state().plane_history.empty());
  EXPECT_TRUE(a.state().cylinder_history.empty());
  // The same scene with friction does allocate it, so the check above can fail.
  Scene frictional = test_support::load_validation("settling_column.toml");
  Simulation& b = test_support::start(frictional);
  for (int k = 0; k < 200; ++k) b.step();
  EXPECT_GT(b.tangential_history_bytes(), 0u);
}

TEST(EffectsCostNothing, SceneWithoutGravityOrWalls_BuildsOnlyTheContactEffect) {
  Scene s = test_support::load_validation("free_granular_gas.toml");
  ASSERT_EQ(s.effect_names.size(), 1u);
  EXPECT_EQ(s.effect_names[0], "contacts");
}
