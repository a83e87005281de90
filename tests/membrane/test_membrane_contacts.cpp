// Issue 4, item 3: grain-triangle contacts. A grain pressed on a face, an edge or a vertex feels
// the Hertz force of its overlap exactly once; sliding across triangle boundaries keeps the
// force and the tangential spring continuous.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "tests/membrane/membrane_fixtures.hpp"
#include "tests/membrane/patch_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::membrane_test;

namespace {

// A rigid (all vertices fixed) flat patch in z = 0 and one grain; mu is the grain-membrane
// friction.
struct PatchSetup {
  State state;
  MaterialTable mats;
  std::unique_ptr<Effect> contacts;
  Workspace ws;

  PatchSetup(double mu, bool friction, double tangential_damping = 0.3)
      : mats(materials(mu, tangential_damping)) {
    state.membrane = membrane_from_mesh(flat_patch(kNu, kNv, kL), kEm, kThickness, kRhoM);
    fix_vertices_in_box(state.membrane, {-1, -1, -1}, {1, 1, 1});
    state.particles.add({0, 0, kR}, {}, {}, kR, 2000.0, 0);
    state.dt = 1.0e-6;
    if (friction)
      contacts = std::make_unique<MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>>(
          mats, 1, 0.2 * kR, ContactTimeStepPolicy{});
    else
      contacts = std::make_unique<MembraneContacts<HertzBrilliantovNormal, NoTangential>>(
          mats, 1, 0.2 * kR, ContactTimeStepPolicy{});
  }
  // Forces at the current positions; the candidate list is rebuilt when asked to.
  void forces(bool rebuild = true) {
    std::fill(state.particles.force.begin(), state.particles.force.end(), Vec3{});
    std::fill(state.particles.torque.begin(), state.particles.torque.end(), Vec3{});
    std::fill(state.membrane.force.begin(), state.membrane.force.end(), Vec3{});
    if (rebuild) contacts->on_rebuild(state, ws);
    contacts->add_forces(state, ws);
  }
  Vec3 membrane_force() const {
    Vec3 f;
    for (const Vec3& v : state.membrane.force) f += v;
    return f;
  }
  std::size_t live() const {
    return dynamic_cast<const MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>*>(
               contacts.get())
               ? dynamic_cast<
                     const MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>*>(
                     contacts.get())
                     ->active_contacts()
               : dynamic_cast<const MembraneContacts<HertzBrilliantovNormal, NoTangential>*>(
                     contacts.get())
                     ->active_contacts();
  }
};

// A closed cuboid from the origin to kCuboidHi, its vertices moved by up to 0.3 kL along each
// axis: triangles of every orientation and size.
constexpr Vec3 kCuboidHi{0.03, 0.016, 0.012};
MembraneState jittered_cuboid(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriangleMesh mesh = cuboid_mesh({0, 0, 0}, kCuboidHi, kL);
  for (Vec3& v : mesh.vertices) v += Vec3{u(rng), u(rng), u(rng)} * (0.3 * kL);
  return membrane_from_mesh(mesh, kEm, kThickness, kRhoM);
}

// The jittered cuboid with 400 grains of mixed radii centred within 0.8 R of random face points
// on either side (face, edge and vertex hits on triangles of every shape); grains and vertices
// move at random velocities of up to speed (m/s) along each axis.
State pressed_cuboid(std::uint64_t seed, double speed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State a;
  a.membrane = jittered_cuboid(rng);
  const Vec3 lo{0, 0, 0}, hi = kCuboidHi;
  for (int i = 0; i < 400; ++i) {
    const double r = kR * (1.0 + 0.4 * u(rng));
    Vec3 x{0.015 + 0.015 * u(rng), 0.008 + 0.008 * u(rng), 0.006 + 0.006 * u(rng)};
    const int axis = i % 3;
    const double side = (u(rng) < 0.0 ? lo[axis] : hi[axis]) + 0.8 * r * u(rng);
    (axis == 0 ? x.x : axis == 1 ? x.y : x.z) = side;
    a.particles.add(x, Vec3{u(rng), u(rng), u(rng)} * speed, Vec3{u(rng), u(rng), u(rng)}, r,
                    2000.0, 0);
  }
  for (std::size_t v = 0; v < a.membrane.size(); ++v)
    a.membrane.velocity[v] = Vec3{u(rng), u(rng), u(rng)} * speed;
  a.dt = 1.0e-6;
  return a;
}

void clear_forces(State& s) {
  std::fill(s.particles.force.begin(), s.particles.force.end(), Vec3{});
  std::fill(s.particles.torque.begin(), s.particles.torque.end(), Vec3{});
  std::fill(s.membrane.force.begin(), s.membrane.force.end(), Vec3{});
}

// Grains and vertices moved by their velocities over 20 dt (the candidates follow: own rebuilds).
void advance(State& s) {
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    s.particles.position[i] += s.particles.velocity[i] * (20.0 * s.dt);
  for (std::size_t v = 0; v < s.membrane.size(); ++v)
    s.membrane.position[v] += s.membrane.velocity[v] * (20.0 * s.dt);
}

// The same bits of every grain's force and torque and every vertex's reaction.
void expect_same_forces(const State& a, const State& b, int step) {
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    ASSERT_EQ(bits(a.particles.force[i]), bits(b.particles.force[i])) << step << " grain " << i;
    ASSERT_EQ(bits(a.particles.torque[i]), bits(b.particles.torque[i])) << step << " grain " << i;
  }
  for (std::size_t v = 0; v < a.membrane.size(); ++v)
    ASSERT_EQ(bits(a.membrane.force[v]), bits(b.membrane.force[v])) << step << " vertex " << v;
}

double hertz(const MaterialTable& mats, double xi) {
  return mats.pair(0, 1).hertz_factor * std::sqrt(kR) * std::pow(xi, 1.5);
}

}  // namespace

TEST(MembraneContacts, GrainPressedOnFaceEdgeAndVertex_FeelsItsHertzForceExactlyOnce) {
  PatchSetup p(0.0, false);
  const MembraneState& m = p.state.membrane;
  const double row = std::sqrt(3.0) / 2.0 * kL;
  const double xi = 1.0e-4;
  // Interior triangle around (8 l, 8 rows): vertex (8l, 8row), edge midpoint, face centroid.
  const Vec3 vertex{8 * kL, 8 * row, 0.0};
  const Vec3 edge_mid{8.5 * kL, 8 * row, 0.0};
  const Vec3 centroid{8.5 * kL, 8 * row + row / 3.0, 0.0};
  const Vec3 cases[] = {centroid, edge_mid, vertex};
  const char* names[] = {"face", "edge", "vertex"};
  for (int c = 0; c < 3; ++c) {
    p.state.particles.position[0] = cases[c] + Vec3{0, 0, kR - xi};
    p.forces();
    const Vec3 f = p.state.particles.force[0];
    EXPECT_EQ(p.live(), 1u) << names[c];
    EXPECT_NEAR(f.z, hertz(p.mats, xi), 1e-12 * hertz(p.mats, xi)) << names[c];
    EXPECT_NEAR(std::hypot(f.x, f.y), 0.0, 1e-12 * f.z) << names[c];
    // Reaction: the vertices carry exactly minus the grain's force.
    EXPECT_LT(norm(p.membrane_force() + f), 1e-14 * f.z) << names[c];
  }
  // Anywhere over the patch interior: one contact with the exact force (random positions, so
  // points near but not on edges and vertices are covered too).
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> ux(4 * kL, 12 * kL), uy(4 * row, 12 * row);
  for (int k = 0; k < 2000; ++k) {
    p.state.particles.position[0] = {ux(gen), uy(gen), kR - xi};
    p.forces();
    ASSERT_EQ(p.live(), 1u) << k;
    ASSERT_NEAR(p.state.particles.force[0].z, hertz(p.mats, xi), 1e-12 * hertz(p.mats, xi)) << k;
  }
  (void)m;
}

TEST(MembraneContacts, GrainInAConcaveCorner_TouchesEachFaceOnce) {
  // Inside a closed cuboid, a grain in a corner touches three faces: three contacts, one each.
  MaterialTable mats = materials(0.0);
  State s;
  s.membrane =
      membrane_from_mesh(cuboid_mesh({0, 0, 0}, {0.02, 0.02, 0.02}, kL), kEm, kThickness, kRhoM);
  fix_vertices_in_box(s.membrane, {-1, -1, -1}, {1, 1, 1});
  const double xi = 1.0e-4;
  s.particles.add({kR - xi, kR - xi, kR - xi}, {}, {}, kR, 2000.0, 0);
  MembraneContacts<HertzBrilliantovNormal, NoTangential> c(mats, 1, 0.2 * kR, {});
  Workspace ws;
  s.dt = 1e-6;
  c.on_rebuild(s, ws);
  c.add_forces(s, ws);
  EXPECT_EQ(c.active_contacts(), 3u);
  const double f = hertz(mats, xi);
  const Vec3 force = s.particles.force[0];
  EXPECT_NEAR(force.x, f, 1e-12 * f);
  EXPECT_NEAR(force.y, f, 1e-12 * f);
  EXPECT_NEAR(force.z, f, 1e-12 * f);
}

namespace {

// Slides the grain at constant velocity along x at height z = R - xi and fixed y, sticking
// (mu huge), and checks every step against the analytic sticking force.
void slide(double y, const char* what) {
  PatchSetup p(1.0e4, true);  // always sticking over the whole path
  const double xi = 1.0e-4, v = 0.5, dt = p.state.dt;
  ParticleArrays& g = p.state.particles;
  g.position[0] = {4 * kL, y, kR - xi};
  g.velocity[0] = {v, 0, 0};
  const ContactParameters& cp = p.mats.pair(0, 1);
  const double f_n = hertz(p.mats, xi);
  const double k_t = cp.tangential_factor * std::sqrt(kR) * std::sqrt(xi);
  const double m_eff = g.mass[0];  // rigid patch: the grain's mass alone
  const long steps = static_cast<long>(8 * kL / (v * dt));
  double worst_fn = 0.0, worst_ft = 0.0, worst_jump = 0.0, prev_ft = 0.0;
  Vec3 at_rebuild{1, 1, 1};
  for (long n = 1; n <= steps; ++n) {
    // Rebuild after 0.1 R of travel, well inside the skin of 0.2 R.
    const bool rebuild = norm(g.position[0] - at_rebuild) > 0.1 * kR;
    if (rebuild) at_rebuild = g.position[0];
    p.forces(rebuild);
    ASSERT_EQ(p.live(), 1u) << what << " step " << n;
    const Vec3 f = g.force[0];
    // Spring after n steps: n v dt; F_t = -(2/3) k_t xi_t - gamma sqrt(m k_t) v_t.
    const double ft_expected =
        -(2.0 / 3.0) * k_t * (n * v * dt) - cp.tangential_damping * std::sqrt(m_eff * k_t) * v;
    worst_fn = std::max(worst_fn, std::abs(f.z - f_n) / f_n);
    worst_ft = std::max(worst_ft, std::abs(f.x - ft_expected) / std::abs(ft_expected));
    // Step-to-step change beyond the spring's own increment (2/3) k_t v dt, relative to |F_t|.
    if (n > 1)
      worst_jump = std::max(worst_jump,
                            std::abs(f.x - prev_ft + (2.0 / 3.0) * k_t * v * dt) / std::abs(f.x));
    prev_ft = f.x;
    ASSERT_LT(norm(p.membrane_force() + f), 1e-12 * f_n);
    g.position[0] += g.velocity[0] * dt;
  }
  std::printf("%s: %ld steps, max |dF_n|/F_n %.3g, max F_t error %.3g, max step jump %.3g\n", what,
              steps, worst_fn, worst_ft, worst_jump);
  // F_n is constant; what differs is round-off of the sticking force (up to 200 F_n here)
  // re-projected on normals that differ in the last bits between face and edge contacts.
  EXPECT_LT(worst_fn, 1e-8) << what;
  EXPECT_LT(worst_ft, 1e-9) << what;    // no spring lost or reset at any triangle boundary
  EXPECT_LT(worst_jump, 0.01) << what;  // no force jump above 1%
  EXPECT_EQ(p.state.membrane.contact_spring.size(), 1u);
}

}  // namespace

TEST(MembraneContacts, SlidingAcrossTriangles_KeepsForceAndSpringHistoryContinuous) {
  const double row = std::sqrt(3.0) / 2.0 * kL;
  slide(6.3 * row, "across faces and edges");
  slide(6.0 * row, "along a row of edges through vertices");
  slide(6.5 * row, "through odd-row vertices");
}

// The effect rebuilds its candidate triangles itself when grain plus vertex motion reaches its
// skin s_m, which follows the motion. A grain that approaches the patch from beyond R + s_m and
// slides across many triangles, evaluated without any global rebuild, gets the same bits of
// force, torque and vertex reactions as one whose candidates are rebuilt at every evaluation;
// the own criterion fired, but not at every evaluation; and s_m grew to its bound.
TEST(MembraneContacts, OwnCandidateRebuilds_GiveTheBitsOfRebuildingEveryStep) {
  using Contacts = MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>;
  PatchSetup own(0.5, true), every(0.5, true);
  const double s_m = Contacts::kSkinFraction * 0.2 * kR;
  const double row = std::sqrt(3.0) / 2.0 * kL;
  const Vec3 start{4 * kL, 8 * row, kR + 3 * s_m}, end{12 * kL, 9 * row, kR - 1e-4};
  const int n = 600;  // ~2.7e-5 m per evaluation, about s_m / 4
  for (PatchSetup* p : {&own, &every}) {
    p->state.particles.position[0] = start;
    p->state.particles.velocity[0] = (end - start) * (1.0 / (n * p->state.dt));
    p->forces(true);  // the one global rebuild of `own`
  }
  int touching = 0;
  for (int k = 1; k <= n; ++k) {
    const Vec3 x = start + (end - start) * (static_cast<double>(k) / n);
    own.state.particles.position[0] = x;
    every.state.particles.position[0] = x;
    own.forces(false);
    every.forces(true);
    ASSERT_NO_FATAL_FAILURE(expect_same_forces(own.state, every.state, k));
    touching += own.live() > 0;
  }
  EXPECT_GT(touching, n / 8);  // pressed into the patch over the last fifth of the path
  const Contacts& c = dynamic_cast<const Contacts&>(*own.contacts);
  // Motion per evaluation 2.7e-5 m: every rebuild comes within kShortInterval evaluations, so s_m
  // grows to its bound of half the neighbour skin, 2.35e-4 m: then one own rebuild per ~9 steps.
  EXPECT_EQ(c.candidate_skin(), Contacts::kMaxSkinFraction * 0.2 * kR);
  EXPECT_GT(c.rebuild_count(), static_cast<std::size_t>(n / 20));
  EXPECT_LT(c.rebuild_count(), static_cast<std::size_t>(n / 5));
}

// The candidate rebuild (a grid of triangles, each in the cells its bounding box covers, searched
// in the 3 x 3 x 3 cells around each grain, with a bounding-sphere pre-test) lists exactly the
// triangles whose closest point lies within R_i + s_m of grain i, ascending: the set a test of
// every triangle against every grain gives. A jittered closed cuboid (triangles of every
// orientation and size) and 400 grains of mixed radii scattered inside, outside and across it.
TEST(MembraneContacts, CandidateRebuild_ListsExactlyTheTrianglesWithinReach_AsTestingEveryPair) {
  using Contacts = MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>;
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State state;
  state.membrane = jittered_cuboid(rng);
  for (int i = 0; i < 400; ++i) {
    const Vec3 x{0.015 + 0.018 * u(rng), 0.008 + 0.011 * u(rng), 0.006 + 0.009 * u(rng)};
    state.particles.add(x, {}, {}, kR * (1.0 + 0.4 * u(rng)), 2000.0, 0);
  }
  state.dt = 1.0e-6;
  const double neighbor_skin = 0.2 * kR;
  Contacts contacts(materials(0.5), 1, neighbor_skin, ContactTimeStepPolicy{});
  Workspace ws;
  contacts.on_rebuild(state, ws);
  const MembraneState& m = state.membrane;
  const double s_m = contacts.candidate_skin();
  EXPECT_EQ(s_m, Contacts::kSkinFraction * neighbor_skin);  // the first build's
  std::size_t listed = 0, grains_with = 0;
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    const Vec3& x = state.particles.position[i];
    const double cut = state.particles.radius[i] + s_m;
    std::vector<std::uint32_t> expected;
    for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
      const TrianglePoint q = closest_point_on_triangle(x, m.position[m.triangles[3 * t]],
                                                        m.position[m.triangles[3 * t + 1]],
                                                        m.position[m.triangles[3 * t + 2]]);
      if (norm2(x - q.point) < cut * cut) expected.push_back(t);
    }
    const std::span<const std::uint32_t> got = contacts.candidates(i);
    ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected) << "grain " << i;
    listed += expected.size();
    grains_with += !expected.empty();
  }
  // The scene tests what it claims: many grains near the skin, several candidates each.
  EXPECT_GT(grains_with, 100u);
  EXPECT_GT(listed, 4 * grains_with);
}

// The local-minimum tests of a grain with at most 64 candidates go through bit masks of its
// candidates sharing each vertex (set at the rebuild); a grain with more scans its hits. Both
// ways give the same contacts: on a jittered closed cuboid with 400 grains of mixed radii pressed
// into it from both sides (face, edge and vertex hits on triangles of every shape), the masks
// and a scan for every grain give the same bits of every grain's force and torque, every
// vertex's reaction and the number of live contacts, over steps that move grains and vertices.
TEST(MembraneContacts, LocalMinimumMasks_GiveTheBitsOfScanningTheHits) {
  using Contacts = MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>;
  State a = pressed_cuboid(20261225, 0.01);
  State b = a;
  Contacts masks(materials(0.5), 1, 0.2 * kR, ContactTimeStepPolicy{});
  Contacts scan(materials(0.5), 1, 0.2 * kR, ContactTimeStepPolicy{});
  scan.set_mask_limit(0);
  Workspace ws;
  std::size_t live = 0, edge_or_vertex = 0;
  for (int step = 0; step < 20; ++step) {
    clear_forces(a), clear_forces(b);
    if (step == 0) masks.on_rebuild(a, ws), scan.on_rebuild(b, ws);
    masks.add_forces(a, ws);
    scan.add_forces(b, ws);
    ASSERT_EQ(masks.active_contacts(), scan.active_contacts()) << step;
    ASSERT_NO_FATAL_FAILURE(expect_same_forces(a, b, step));
    live += masks.active_contacts();
    // Live contacts on an edge or vertex of their triangle: the closest point to the grain's
    // centre has a barycentric weight of exactly 0.
    const MembraneState& m = a.membrane;
    std::vector<std::size_t> index_of(a.particles.size());
    for (std::size_t i = 0; i < a.particles.size(); ++i) index_of[a.particles.id[i]] = i;
    for (std::size_t c = 0; c < m.contact_point.size(); ++c) {
      const std::uint32_t t = m.contact_triangle[c];
      const TrianglePoint q = closest_point_on_triangle(
          a.particles.position[index_of[m.contact_particle[c]]], m.position[m.triangles[3 * t]],
          m.position[m.triangles[3 * t + 1]], m.position[m.triangles[3 * t + 2]]);
      edge_or_vertex += q.w[0] == 0.0 || q.w[1] == 0.0 || q.w[2] == 0.0;
    }
    advance(a), advance(b);
  }
  // The scene tests what it claims: many live contacts, some of them on edges or vertices.
  EXPECT_GT(live, 20u * 200u);
  EXPECT_GT(edge_or_vertex, 0u);
}

// The candidate skin s_m follows the motion and the forces do not: on the pressed jittered
// cuboid, grains and vertices creeping at up to 5e-4 m/s along each axis rebuild their candidates
// more than 300 evaluations apart, and s_m shrinks by kSkinStep at each of those rebuilds; sped
// up 200 times they rebuild within 100 evaluations, and s_m grows by kSkinStep per rebuild to its
// bound, half the neighbour skin. All along, the forces, torques and reactions have the bits of
// rebuilding the candidates at every evaluation.
TEST(MembraneContacts, CandidateSkin_FollowsTheMotion_WithTheBitsOfRebuildingEveryStep) {
  using Contacts = MembraneContacts<HertzBrilliantovNormal, KruggelEmdenTangential>;
  State a = pressed_cuboid(20261227, 5e-4);
  State b = a;
  const double neighbor_skin = 0.2 * kR;
  Contacts own(materials(0.5), 1, neighbor_skin, ContactTimeStepPolicy{});
  Contacts every(materials(0.5), 1, neighbor_skin, ContactTimeStepPolicy{});
  Workspace ws;
  std::size_t live = 0;
  const int slow = 1500, fast = 200;
  for (int step = 0; step < slow + fast; ++step) {
    if (step == slow) {
      // The slow phase's own rebuilds (after the first build) all came after long intervals:
      // the motion of an evaluation is at most 20 dt 2 sqrt(3) 5e-4 m/s = 3.5e-8 m, so s_m took
      // at least 540 of them.
      const std::size_t shrinks = own.rebuild_count() - 1;
      EXPECT_GE(shrinks, 2u);
      EXPECT_DOUBLE_EQ(own.candidate_skin(), Contacts::kSkinFraction * neighbor_skin /
                                                 std::pow(Contacts::kSkinStep, shrinks));
      for (State* s : {&a, &b}) {
        for (Vec3& v : s->particles.velocity) v = v * 200.0;
        for (Vec3& v : s->membrane.velocity) v = v * 200.0;
      }
    }
    clear_forces(a), clear_forces(b);
    own.add_forces(a, ws);
    every.on_rebuild(b, ws);
    every.add_forces(b, ws);
    ASSERT_EQ(own.active_contacts(), every.active_contacts()) << step;
    ASSERT_NO_FATAL_FAILURE(expect_same_forces(a, b, step));
    live += own.active_contacts();
    advance(a), advance(b);
  }
  EXPECT_EQ(own.candidate_skin(), Contacts::kMaxSkinFraction * neighbor_skin);
  // The scene tests what it claims: live contacts throughout.
  EXPECT_GT(live, static_cast<std::size_t>(slow + fast) * 100u);
}

// A grain with more candidates than the masks hold (here 90-320: a 12 mm grain on a patch of 1 mm
// triangles) takes the scan: pressed anywhere on the patch, one contact with the exact Hertz
// force of its overlap.
TEST(MembraneContacts, GrainWithMoreCandidatesThanTheMasksHold_FeelsItsHertzForceExactlyOnce) {
  const double l = 1.0e-3, r = 0.012, xi = 3.0e-4;
  const MaterialTable mats = materials(0.0);
  State s;
  s.membrane = membrane_from_mesh(flat_patch(32, 32, l), kEm, kThickness, kRhoM);
  fix_vertices_in_box(s.membrane, {-1, -1, -1}, {1, 1, 1});
  s.particles.add({16 * l, 14 * l, r - xi}, {}, {}, r, 2000.0, 0);
  s.dt = 1.0e-6;
  MembraneContacts<HertzBrilliantovNormal, NoTangential> c(mats, 1, 0.2 * r, {});
  Workspace ws;
  const double f_hertz = mats.pair(0, 1).hertz_factor * std::sqrt(r) * std::pow(xi, 1.5);
  std::mt19937_64 gen(12);
  std::uniform_real_distribution<double> ux(12 * l, 20 * l), uy(10 * l, 18 * l);
  for (int k = 0; k < 200; ++k) {
    s.particles.position[0] = {ux(gen), uy(gen), r - xi};
    s.particles.force[0] = Vec3{};
    c.on_rebuild(s, ws);
    c.add_forces(s, ws);
    ASSERT_GT(c.candidates(0).size(), 64u) << k;
    ASSERT_EQ(c.active_contacts(), 1u) << k;
    ASSERT_NEAR(s.particles.force[0].z, f_hertz, 1e-12 * f_hertz) << k;
  }
}
