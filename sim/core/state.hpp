#pragma once
// The mutable state of a run: everything that changes in time and everything exact restart needs.
// Read-only parameters live in the effects and the MaterialTable (the model).
#include <array>
#include <cstdint>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam {

// Tangential spring history of one family of contacts (particle pairs, or one wall's contacts).
// spring[k] belongs to the k-th candidate of the matching contact list; key[k] identifies the
// contact by stable ids, so history survives list rebuilds and restarts.
struct ContactHistory {
  std::vector<std::uint64_t> key;
  std::vector<Vec3> spring;
  std::size_t size() const { return spring.size(); }
  std::size_t bytes() const {
    return key.capacity() * sizeof(std::uint64_t) + spring.capacity() * sizeof(Vec3);
  }
};

// A plane wall: the point and normal (into the domain) move with the wall.
struct PlaneState {
  Vec3 point;
  Vec3 normal;
  Vec3 velocity;  // m/s, current (prescribed or servo-controlled)
  Vec3 force;     // N, total force exerted by the particles on the wall
  Vec3 travel;    // m, displacement since the last neighbour rebuild
};

// A velocity change a stage started at run time (the cyclic bend's reversals): the velocity goes
// from `from` to `to` over [start, start + duration] with the cycloidal profile of
// velocity_ramp_fraction() (sim/boundaries/wall_geometry.hpp), then stays at `to`. `force` is the
// wall's force when the change began (the stage's record of the turning load). duration = 0: no
// change so far. The last change stays recorded after it is over (the stage reads its phase
// from it), and is checkpointed, so a resumed run continues it exactly.
struct VelocityChange {
  Vec3 from;
  Vec3 to;
  Vec3 force;             // N
  double start = 0.0;     // s
  double duration = 0.0;  // s
  bool recorded() const { return duration > 0.0; }
  bool active_at(double t) const { return recorded() && t < start + duration; }
};

// A cylinder (axis through point along unit axis), moving rigidly.
struct CylinderState {
  Vec3 point;
  Vec3 axis;
  Vec3 velocity;
  Vec3 force;
  Vec3 travel;
  VelocityChange change;
};

// The membrane: a closed triangulated skin of mass points joined by edge springs
// (docs/physics.md, "Membrane"). Plain arrays, all empty for a scene without [membrane].
struct MembraneState {
  std::vector<Vec3> position;            // m, per vertex
  std::vector<Vec3> velocity;            // m/s
  std::vector<Vec3> force;               // N, total from all effects at the current step
  std::vector<double> mass;              // kg, consistent lumped mass
  std::vector<double> inv_mass;          // 1/kg; 0 for a fixed vertex
  std::vector<std::uint32_t> fixed;      // 1 = translation fixed (support), 0 = free
  std::vector<std::uint32_t> triangles;  // 3 vertex indices per triangle, outward orientation
  std::vector<std::uint32_t> edges;      // 2 vertex indices per edge (lower index first)
  std::vector<double> rest_length;       // m, per edge
  std::vector<double> stiffness;         // N/m, per edge: k_e = E_m t (A_1 + A_2) / |e|^2
  // Grain-membrane tangential springs, one per live contact, ordered by particle id; a contact
  // is identified by the particle id and its contact point, so it survives triangle changes.
  std::vector<std::uint32_t> contact_particle;
  std::vector<std::uint32_t> contact_triangle;  // triangle that owned the contact last step
  std::vector<Vec3> contact_point;              // m
  std::vector<Vec3> contact_spring;             // m
  std::size_t size() const { return position.size(); }
  std::size_t triangle_count() const { return triangles.size() / 3; }
  std::size_t edge_count() const { return edges.size() / 2; }
};

struct State {
  ParticleArrays particles;
  std::vector<PlaneState> planes;
  std::vector<CylinderState> cylinders;
  ContactHistory pair_history;                   // empty unless the tangential law has history
  std::vector<ContactHistory> plane_history;     // one per plane (empty without friction)
  std::vector<ContactHistory> cylinder_history;  // one per cylinder
  MembraneState membrane;                        // empty without [membrane]
  double time = 0.0;                             // s
  std::int64_t step = 0;
  double dt = 0.0;                           // s
  std::array<std::uint64_t, 4> rng_state{};  // the scene's random stream after set-up
};

}  // namespace granbeam
