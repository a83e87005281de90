// The explicitly vectorised contact kernel gives exactly the bits of the scalar reference path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <utility>

#include "sim/contact/contact_laws.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/contact/tangential_laws.hpp"
#include "sim/integrate/velocity_verlet.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

namespace {

State run_kernel(const std::string& scene, const std::string& kernel, long steps,
                 std::vector<std::string> sets = {}) {
  sets.push_back("effects.contacts.kernel=\"" + kernel + "\"");
  Scene s = load_scene_file(scene, sets);
  Simulation& sim = start(s);
  for (long k = 0; k < steps; ++k) sim.step();
  return sim.state();
}

using FrictionalContacts = ParticleContacts<HertzBrilliantovNormal, KruggelEmdenTangential>;

const FrictionalContacts* frictional_contacts(const Simulation& sim) {
  for (const auto& e : sim.effects())
    if (const auto* c = dynamic_cast<const FrictionalContacts*>(e.get())) return c;
  return nullptr;
}

// The settling column without its radius-growth effect (which makes every step refilter): the
// grains fall and stir under gravity, so contacts form and break between refilters.
std::string column_without_growth() {
  std::ifstream in(validation_scene("settling_column.toml"));
  std::string text(std::istreambuf_iterator<char>(in), {});
  const auto at = text.find("[effects.radius_growth]");
  const auto end = text.find("[effects.background_damping]");
  if (at == std::string::npos || end == std::string::npos || end < at) return {};
  text.erase(at, end - at);
  const auto path = scratch("column_without_growth.toml");
  std::ofstream(path) << text;
  return path.string();
}

struct KernelRun {
  State state;
  std::size_t refilters = 0;
  long steps = 0;
  double growth = 1.0;      // final over initial radius of particle 0
  double love_weber = 0.0;  // the contacts' Love-Weber trace of the last force evaluation
};

// Steps the scene; every `scale_every` steps (0: never) scales all radii by 1.002 between steps,
// as the prepare stage's growth does (no effect changes radii: the drift measures the growth).
KernelRun run_scene(const std::string& scene, const std::string& kernel, long steps,
                    long scale_every) {
  Scene s = load_scene_file(scene, {"effects.contacts.kernel=\"" + kernel + "\""});
  Simulation& sim = start(s);
  const double r0 = sim.state().particles.radius.at(0);
  for (long k = 0; k < steps; ++k) {
    if (scale_every > 0 && k % scale_every == scale_every - 1) {
      ParticleArrays& p = sim.state().particles;
      for (std::size_t i = 0; i < p.size(); ++i) p.set_radius(i, p.radius[i] * 1.002, 2000.0);
    }
    sim.step();
  }
  const FrictionalContacts* c = frictional_contacts(sim);
  return {sim.state(), c ? c->near_refilters() : 0, steps, sim.state().particles.radius[0] / r0,
          c ? c->love_weber_trace(sim.state()) : 0.0};
}

// The vectorised and the scalar path on the same scene; their states must agree bit for bit.
std::pair<KernelRun, KernelRun> both_kernels(const std::string& scene, long steps,
                                             long scale_every) {
  std::pair<KernelRun, KernelRun> r{run_scene(scene, "vectorized", steps, scale_every),
                                    run_scene(scene, "scalar", steps, scale_every)};
  EXPECT_EQ(state_difference(r.first.state, r.second.state), "");
  return r;
}

}  // namespace

TEST(VectorizedKernel, DensePeerPacking_MatchesScalarReferenceBitForBit) {
  const std::string scene =
      std::string(GRANBEAM_SOURCE_DIR) + "/experiments/bench/dense_packing_10k.toml";
  const auto [a, b] = both_kernels(scene, 300, 0);
  EXPECT_EQ(a.love_weber, b.love_weber);
  std::size_t live = 0;
  for (const Vec3& sp : a.state.pair_history.spring) live += sp != Vec3{};
  EXPECT_GT(live, 20000u);  // most of the ~31k contacts carry a spring
}

TEST(VectorizedKernel, GrowingFrictionalColumn_MatchesScalarReferenceBitForBit) {
  // Radius growth: the kernel recomputes sqrt(R_eff) and m_eff each step instead of caching.
  const State a = run_kernel(validation_scene("settling_column.toml"), "vectorized", 3000);
  const State b = run_kernel(validation_scene("settling_column.toml"), "scalar", 3000);
  EXPECT_EQ(state_difference(a, b), "");
}

TEST(VectorizedKernel, FrictionlessGas_MatchesScalarReferenceBitForBit) {
  const State a = run_kernel(validation_scene("elastic_gas_in_box.toml"), "vectorized", 3000);
  const State b = run_kernel(validation_scene("elastic_gas_in_box.toml"), "scalar", 3000);
  EXPECT_EQ(state_difference(a, b), "");
}

TEST(VectorizedKernel, FrictionalGasAtSpeed_MatchesScalarReferenceBitForBit) {
  // Collisions at ~5 m/s turn a contact's tangent plane by ~1e-3 rad per step, past the spring
  // rotation's series bound (KruggelEmdenTangential::kSeriesBound): lanes of one group take the
  // series and the square root side by side, and slip and stick mix as well.
  const std::vector<std::string> sets = {
      "materials.grain.friction=0.5", "materials.grain.tangential_damping=0.3",
      "materials.grain.dissipation_A=2.0e-6", "effects.contacts.tangential=\"kruggel_emden\"",
      "particles.random.random_speed=5.0"};
  const State a = run_kernel(validation_scene("elastic_gas_in_box.toml"), "vectorized", 3000, sets);
  const State b = run_kernel(validation_scene("elastic_gas_in_box.toml"), "scalar", 3000, sets);
  EXPECT_EQ(state_difference(a, b), "");
  std::size_t live = 0;
  for (const Vec3& sp : a.pair_history.spring) live += sp != Vec3{};
  EXPECT_GT(live, 0u);  // contacts with springs at the end
}

TEST(VectorizedKernel, SettlingColumnBetweenNearRefilters_MatchesScalarReferenceBitForBit) {
  // Between refilters the kernel evaluates only the pairs that were near contact: a pair it
  // missed, or a spring it kept after a separation, would change these bits.
  const std::string scene = column_without_growth();
  ASSERT_FALSE(scene.empty());
  const auto [a, b] = both_kernels(scene, 3000, 0);
  // The trace sums touching pair q of a block in sum q % 8 on both paths: the same bits.
  EXPECT_EQ(a.love_weber, b.love_weber);
  EXPECT_NE(a.love_weber, 0.0);
  // Both paths ran: refilters happened, and most force evaluations reused the near pairs.
  EXPECT_GT(a.refilters, 1u);
  EXPECT_LT(a.refilters, static_cast<std::size_t>(a.steps / 2));
  std::filesystem::remove(scene);
}

TEST(VectorizedKernel, RadiiScaledBetweenSteps_NearPairsFollowTheGrowthBitForBit) {
  // Radii changed outside any effect (the prepare stage's growth) move surfaces without moving
  // centres: the near pairs must be refiltered by the radius growth the drift measures.
  const std::string scene = column_without_growth();
  ASSERT_FALSE(scene.empty());
  const KernelRun a = both_kernels(scene, 2000, 100).first;
  EXPECT_NEAR(a.growth, std::pow(1.002, 20), 1e-12);  // all 20 scalings applied
  std::filesystem::remove(scene);
}

namespace {

// The column scene on one path for `steps` steps: every `record_every` steps (0: never) one
// force evaluation through the recording (reference) path; at step `halve_at` (0: never) every
// spring halved from outside, between steps.
State interrupted_run(const std::string& scene, const std::string& kernel, long steps,
                      long record_every, long halve_at) {
  Scene s = load_scene_file(scene, {"effects.contacts.kernel=\"" + kernel + "\""});
  Simulation& sim = start(s);
  FrictionalContacts* c = nullptr;
  for (const auto& e : sim.effects())
    if (auto* f = dynamic_cast<FrictionalContacts*>(e.get())) c = f;
  EXPECT_NE(c, nullptr);
  for (long k = 1; k <= steps; ++k) {
    if (c) c->set_recording(record_every > 0 && k % record_every == 0);
    sim.step();
    if (k == halve_at)
      for (Vec3& sp : sim.state().pair_history.spring) sp = sp * 0.5;
  }
  return sim.state();
}

}  // namespace

TEST(VectorizedKernel, SpringsKeptInNearOrder_AreWrittenBackForEveryReaderBitForBit) {
  // Between refilters the vector kernel keeps the near pairs' springs in its own order; the
  // reference path (the recording steps of a bend), a change of the springs from outside and the
  // final read must all see, or take, the state's springs: the same bits as the reference path.
  const std::string scene = column_without_growth();
  ASSERT_FALSE(scene.empty());
  const State ref = interrupted_run(scene, "scalar", 3000, 0, 1501);
  EXPECT_EQ(state_difference(ref, interrupted_run(scene, "vectorized", 3000, 0, 1501)), "");
  EXPECT_EQ(state_difference(ref, interrupted_run(scene, "vectorized", 3000, 37, 1501)), "");
  // The halving matters (a run without it differs), so the comparisons above can fail.
  EXPECT_NE(state_difference(ref, interrupted_run(scene, "scalar", 3000, 0, 0)), "");
  std::filesystem::remove(scene);
}

namespace {

// n particles with random state, forces and references.
ParticleArrays random_particles(std::mt19937_64& g, int n, std::vector<Vec3>& xr,
                                std::vector<double>& rr) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto v3 = [&] { return Vec3{u(g), u(g), u(g)}; };
  ParticleArrays p;
  for (int i = 0; i < n; ++i) {
    p.add(v3(), v3(), v3(), 0.01 * (1.5 + u(g)), 2000.0, 0);
    p.force.back() = v3() * 1e-3, p.torque.back() = v3() * 1e-6;
    xr.push_back(p.position.back() + v3() * 1e-3);
    rr.push_back(p.radius.back() * (1.0 + 1e-3 * u(g)));
  }
  return p;
}

}  // namespace

TEST(VectorizedKernel, DriftPass_VectorLoopMatchesScalarLoopBitForBit) {
  // The drift's 8-particle loop (AVX-512 builds) against its scalar loop: kick (one or two),
  // drift, both motion maxima and the kernel rows, bit for bit. Many small sets (one to three
  // groups of 8 and a tail), so that the maxima see the distances of few particles.
  std::mt19937_64 g(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 8 + trial % 19;
    std::vector<Vec3> xr, xr2;
    std::vector<double> rr, rr2;
    const ParticleArrays p0 = random_particles(g, n, xr, rr);
    random_particles(g, n, xr2, rr2);
    const int kicks = 1 + trial % 2;
    ParticleArrays a = p0, b = p0;
    std::vector<double> rows_a(4 * p0.size()), rows_b(4 * p0.size());
    DriftTracking ta{&xr, &rr, &xr2, &rr2, rows_a.data()}, tb = ta;
    tb.rows = rows_b.data(), tb.scalar = true;
    if (kicks == 2)
      kick_drift_tracked<2>(a, 1e-4, ta), kick_drift_tracked<2>(b, 1e-4, tb);
    else
      kick_drift_tracked(a, 1e-4, ta), kick_drift_tracked(b, 1e-4, tb);
    ASSERT_EQ(a.position, b.position) << trial;
    ASSERT_EQ(a.velocity, b.velocity) << trial;
    ASSERT_EQ(a.angular_velocity, b.angular_velocity) << trial;
    ASSERT_EQ(rows_a, rows_b) << trial;
    ASSERT_EQ(ta.motion, tb.motion) << trial;
    ASSERT_EQ(ta.motion2, tb.motion2) << trial;
    ASSERT_GT(ta.motion, 0.0);
    ASSERT_NE(a.position, p0.position);
  }
}

// Every pair of registered laws (sim/contact/contact_laws.hpp), pairs and planes alike, on the
// frictional gas at speed: a law added to the registry is run through both paths here.
TEST(ContactLaws, EveryRegisteredLawPair_GivesTheScalarPathsBitsInTheVectorPath) {
  auto split = [](const std::string& list) {
    std::vector<std::string> out;
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t end = std::min(list.find(", ", at), list.size());
      out.push_back(list.substr(at, end - at));
      at = end + 2;
    }
    return out;
  };
  const auto normals = split(law_names<NormalLaws>());
  const auto tangentials = split(law_names<TangentialLaws>());
  ASSERT_EQ(normals.size(), std::tuple_size_v<NormalLaws>);
  ASSERT_EQ(tangentials.size(), std::tuple_size_v<TangentialLaws>);
  for (const std::string& normal : normals)
    for (const std::string& tangential : tangentials) {
      SCOPED_TRACE(normal + " + " + tangential);
      const std::vector<std::string> sets = {"materials.grain.friction=0.5",
                                             "materials.grain.tangential_damping=0.3",
                                             "materials.grain.dissipation_A=2.0e-6",
                                             "effects.contacts.normal=\"" + normal + "\"",
                                             "effects.contacts.tangential=\"" + tangential + "\"",
                                             "particles.random.random_speed=5.0"};
      const State a =
          run_kernel(validation_scene("elastic_gas_in_box.toml"), "vectorized", 1500, sets);
      const State b = run_kernel(validation_scene("elastic_gas_in_box.toml"), "scalar", 1500, sets);
      EXPECT_EQ(state_difference(a, b), "");
      double wall_force = 0.0;
      for (const PlaneState& w : a.planes) wall_force += norm(w.force);
      EXPECT_GT(wall_force, 0.0);  // the walls' contact path ran too
    }
}
