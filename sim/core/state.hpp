#pragma once
// The mutable state of a run: everything that changes in time and everything exact restart needs.
// Read-only parameters live in the effects and the MaterialTable (the model).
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
  std::size_t bytes() const { return key.capacity() * sizeof(std::uint64_t) + spring.capacity() * sizeof(Vec3); }
};

// A plane wall: the point and normal (into the domain) move with the wall.
struct PlaneState {
  Vec3 point;
  Vec3 normal;
  Vec3 velocity;   // m/s, current (prescribed or servo-controlled)
  Vec3 force;      // N, total force exerted by the particles on the wall
  Vec3 travel;     // m, displacement since the last neighbour rebuild
};

// A cylinder (axis through point along unit axis), moving rigidly.
struct CylinderState {
  Vec3 point;
  Vec3 axis;
  Vec3 velocity;
  Vec3 force;
  Vec3 travel;
};

struct State {
  ParticleArrays particles;
  std::vector<PlaneState> planes;
  std::vector<CylinderState> cylinders;
  ContactHistory pair_history;                    // empty unless the tangential law has history
  std::vector<ContactHistory> plane_history;      // one per plane (empty without friction)
  std::vector<ContactHistory> cylinder_history;   // one per cylinder
  double time = 0.0;        // s
  std::int64_t step = 0;
  double dt = 0.0;          // s
};

}  // namespace granbeam
