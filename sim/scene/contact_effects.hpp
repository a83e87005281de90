#pragma once
// The contact effects of the laws [effects.contacts] chose: grain pairs, each kind of wall and the
// grain-membrane contacts, all with the same normal and tangential law.
#include <optional>

#include "sim/boundaries/wall_scene.hpp"
#include "sim/contact/contact_scene.hpp"
#include "sim/engine/effect.hpp"
#include "sim/membrane/membrane_scene.hpp"

namespace granbeam {

// Appends them to `effects` (pairs, planes, cylinders, membrane: the order forces are summed in)
// and sizes the walls' spring history when the tangential law keeps one.
void add_contact_effects(EffectList& effects, State& state, const MaterialTable& mats,
                         const ContactSettings& settings, SceneWalls walls, double skin,
                         const std::optional<MembraneSettings>& membrane);

}  // namespace granbeam
