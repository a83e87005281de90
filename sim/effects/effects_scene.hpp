#pragma once
// The body effects and the beam monitor of a scene's [effects] table (docs/scene-format.md,
// "effects"), one reader each, beside the effects they configure. The contact effects and the
// membrane's are read by their own modules (sim/contact/contact_scene.hpp,
// sim/membrane/membrane_scene.hpp).
#include <memory>
#include <span>

#include "sim/contact/materials.hpp"
#include "sim/core/config.hpp"
#include "sim/core/state.hpp"
#include "sim/engine/effect.hpp"

namespace granbeam {

// What a reader may look at besides its own table.
struct EffectContext {
  const MaterialTable& materials;
  const State& state;
};

// One listed effect: its [effects.<table>] and the reader that makes it.
struct EffectReader {
  const char* table;
  std::unique_ptr<Effect> (*read)(const ConfigTable& t, const EffectContext& context);
};

// The registry, in the order the effects are added (that order is part of the results: forces
// are summed in it).
std::span<const EffectReader> effect_readers();

// Appends, in registry order, every effect whose table [effects] lists.
void add_listed_effects(const ConfigTable& effects, const EffectContext& context, EffectList& out);

}  // namespace granbeam
