#pragma once
// The scene's [membrane] table (docs/scene-format.md, "membrane") and what it adds: its effects,
// its contacts with the grains, and the vertex radius of the walls that act on it.
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/boundaries/wall_geometry.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/core/config.hpp"
#include "sim/engine/effect.hpp"
#include "sim/membrane/membrane_contacts.hpp"
#include "sim/membrane/membrane_pressure.hpp"

namespace granbeam {

struct MembraneSettings {
  int material = 0;               // material of the grain-membrane and vertex-wall contacts
  double vertex_radius = 3.0e-4;  // m
  double damping = 0.15;          // gamma_m
  std::optional<PressureRamp> pressure;
};

// Reads [membrane] (nullopt without it) and meshes it into state.membrane. A state that already
// holds a membrane (restored from a checkpoint) keeps it, after checking it has the mesh the
// config describes.
std::optional<MembraneSettings> read_membrane(const ConfigTable& root, const MaterialTable& mats,
                                              State& state);

// The mesh has at least two rows of triangles across every side but the longest (cuboid_mesh):
// an edge longer than half the box's smallest side would not be the mesh's. Notes the problem on
// t's key edge_length (`given`: the keys the box came from, as in ConfigTable::problem). The scene
// and the beam config (its box is the membrane's) share this check.
void check_edge_length(const ConfigTable& t, double edge, const Vec3& box,
                       std::initializer_list<std::string> given);

// Gives walls that act on the membrane its vertex radius and material; refuses them without one.
void finish_wall_targets(std::vector<PlaneSpec>& planes, std::vector<CylinderSpec>& cylinders,
                         const std::optional<MembraneSettings>& membrane,
                         const std::string& source);

// Edge springs and (with [membrane.pressure]) the confining pressure.
void add_membrane_effects(EffectList& effects, const MembraneSettings& membrane);

// Grain-membrane contacts with the scene's contact laws.
template <class Normal, class Tangential>
void add_membrane_contacts(EffectList& effects, const MaterialTable& mats,
                           const std::optional<MembraneSettings>& membrane, double skin,
                           ContactTimeStepPolicy policy) {
  if (membrane)
    effects.push_back(std::make_unique<MembraneContacts<Normal, Tangential>>(
        mats, membrane->material, skin, policy));
}

}  // namespace granbeam
