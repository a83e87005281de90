#include "sim/scene/particle_sources.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "sim/contact/contact_scene.hpp"
#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"
#include "sim/core/key_rules.hpp"
#include "sim/core/placement.hpp"
#include "sim/core/rng.hpp"
#include "sim/io/lammps_data.hpp"

namespace granbeam {

namespace {

// Memory per particle for the estimate that refuses a scene before it allocates: the state
// arrays (~200 B), contact history, neighbour lists and the pair kernel's buffers. An upper
// estimate: measured runs hold less.
constexpr double kBytesPerParticle = 2048.0;

void read_random(const ConfigTable& g, const MaterialTable& mats, ParticleArrays& p, Rng& rng) {
  RandomPlacement spec;
  spec.count = static_cast<std::size_t>(g.integer("count", 0, 0, 100000000));
  if (spec.count == 0) g.fail("count", "missing or zero (number of particles)");
  spec.box_min = g.vec3("box_min");
  spec.box_max = g.vec3("box_max");
  const auto r = g.numbers("radius", 2);
  constexpr KeyRule kR = rules::kGrainRadius;
  if (!(r[0] >= kR.lo && r[1] >= r[0] && r[1] <= kR.hi))
    g.fail("radius", fmt::format("expected [r_min, r_max] in m with {:g} <= r_min <= r_max <= {:g}",
                                 kR.lo, kR.hi));
  // What the particles will hold (state, contact and neighbour buffers, output frames).
  check_memory_estimate(static_cast<double>(spec.count) * kBytesPerParticle,
                        fmt::format("{}: {}.count = {}", g.source(), g.path(), spec.count));
  spec.radius_min = r[0];
  spec.radius_max = r[1];
  spec.material = material_index(mats, g, "material");
  spec.density = mats.material(spec.material).density;
  spec.velocity = g.vec3("velocity", {});
  spec.random_speed = g.number("random_speed", 0.0, 0.0, 1.0e3, "m/s");
  const std::size_t first = p.size();
  place_random(p, spec, rng, g.path() + " in " + g.source());
  p.sort_spatially(first);
}

void read_lammps(const ConfigTable& g, const MaterialTable& mats, ParticleArrays& p,
                 const std::string& base_dir, std::vector<std::string>& read_files) {
  std::filesystem::path file = g.string("file");
  if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
  const int m = material_index(mats, g, "material");
  const LammpsData data = read_lammps_data(file.string());
  read_files.push_back(file.string());
  const std::size_t first = p.size();
  for (const LammpsSphere& s : data.atoms)
    p.add(s.position, s.velocity, s.angular_velocity, 0.5 * s.diameter, mats.material(m).density,
          m);
  p.sort_spatially(first);
}

// An explicit particle, a generator, or both in the same table (TOML nests [particles.random]
// into the last [[particles]] element).
void read_particles(const ConfigTable& t, const MaterialTable& mats, ParticleArrays& p, Rng& rng,
                    const std::string& base_dir, std::vector<std::string>& read_files) {
  if (t.has("position")) {
    const int m = material_index(mats, t, "material");
    const double r = t.number("radius", rules::kGrainRadius.lo, rules::kGrainRadius.hi, "m");
    p.add(t.vec3("position"), t.vec3("velocity", {}), t.vec3("angular_velocity", {}), r,
          mats.material(m).density, m);
  }
  if (auto g = t.table("random")) read_random(*g, mats, p, rng);
  if (auto g = t.table("lammps_data")) read_lammps(*g, mats, p, base_dir, read_files);
}

}  // namespace

void read_particle_sources(const ConfigTable& root, const MaterialTable& mats,
                           const State* restored, std::uint64_t seed, const std::string& base_dir,
                           const std::string& source, State& state,
                           std::vector<std::string>& read_files) {
  Rng rng(seed);
  if (restored) {
    root.skip("particles");
    state = *restored;
  } else if (root.is_array("particles")) {
    for (const ConfigTable& t : root.table_array("particles"))
      read_particles(t, mats, state.particles, rng, base_dir, read_files);
  } else if (auto t = root.table("particles")) {
    // `particles` as a plain table: [particles.random] and/or [particles.lammps_data].
    read_particles(*t, mats, state.particles, rng, base_dir, read_files);
  }
  if (!restored) state.rng_state = rng.raw_state();
  for (std::size_t i = 0; i < state.particles.size(); ++i)
    if (state.particles.material[i] >= mats.size())
      throw InputError(
          fmt::format("{}: particle {} refers to material {} but the config defines {}", source, i,
                      state.particles.material[i], mats.size()));
  if (state.particles.size() == 0)
    throw InputError(fmt::format("{}: the scene has no particles", source));
}

}  // namespace granbeam
