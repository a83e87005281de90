#pragma once
// The scene's [materials.NAME], [[interactions]] and [effects.contacts] tables
// (docs/scene-format.md), read beside the laws and materials they configure.
#include <string>

#include "sim/contact/materials.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/core/config.hpp"

namespace granbeam {

// What [effects.contacts] chose.
struct ContactSettings {
  ContactTimeStepPolicy policy;
  std::string normal;      // a name in NormalLaws (sim/contact/contact_laws.hpp)
  std::string tangential;  // a name in TangentialLaws; "none" when no pair has friction
  bool between_particles = true;
};

// [materials.NAME] (at least one), [[interactions]] and
// effects.contacts.tangential_stiffness_factor.
MaterialTable read_materials(const ConfigTable& root, const std::string& source);

// The index of the material named by t's key; refuses a name without [materials.NAME].
int material_index(const MaterialTable& table, const ConfigTable& t, const std::string& key);

// [effects.contacts]; `policy` brings the time-step fractions of [run]. `effects` is the
// [effects] table (radius growth makes the pair kernel recompute the radii-dependent factors).
ContactSettings read_contact_settings(const ConfigTable& contacts, const ConfigTable& effects,
                                      const MaterialTable& mats, ContactTimeStepPolicy policy);

}  // namespace granbeam
