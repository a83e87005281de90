#pragma once
// Particle arrays, one array per property (structure of arrays), indexed by particle slot.
// Slot order equals stable-id order; ids never change during a run.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam {

struct ParticleArrays {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, total from all effects at the current step
  std::vector<Vec3> torque;            // N m
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inv_mass;        // 1/kg
  std::vector<double> inv_inertia;     // 1/(kg m^2), solid sphere I = (2/5) m R^2
  std::vector<std::uint32_t> id;       // stable id
  std::vector<std::int32_t> material;  // index into the material table
  // Counts set_radius calls: what caches of radius-derived quantities compare against.
  std::uint64_t radius_version = 0;

  std::size_t size() const { return position.size(); }

  // Appends one sphere; mass and inertia follow from radius and density.
  void add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density, int mat);
  // Sets radius and recomputes mass and inertia at fixed density.
  void set_radius(std::size_t i, double r, double density);
  // Reorders slots [first, size) along a Morton (Z-order) curve of their positions and renumbers
  // their ids in the new order: neighbours in space become neighbours in memory.
  void sort_spatially(std::size_t first);
};

// A position and radius as the row [x y z R] of the contact kernel (4 doubles at row).
inline void write_position_row(const Vec3& x, double r, double* row) {
  row[0] = x.x, row[1] = x.y, row[2] = x.z, row[3] = r;
}
// Particle i's row.
inline void write_position_row(const ParticleArrays& p, std::size_t i, double* row) {
  write_position_row(p.position[i], p.radius[i], row);
}

}  // namespace granbeam
