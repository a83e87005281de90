#include "sim/scene/contact_effects.hpp"

#include <memory>
#include <utility>

#include "sim/boundaries/wall_contacts.hpp"
#include "sim/contact/contact_laws.hpp"
#include "sim/contact/particle_contacts.hpp"

namespace granbeam {

namespace {

template <class Normal, class Tangential>
void add_with_laws(EffectList& effects, State& state, const MaterialTable& mats,
                   const ContactSettings& s, SceneWalls walls, double skin,
                   const std::optional<MembraneSettings>& membrane) {
  if (s.between_particles)
    effects.push_back(std::make_unique<ParticleContacts<Normal, Tangential>>(mats, s.policy));
  if (!walls.planes.empty()) {
    if constexpr (Tangential::kHasHistory) state.plane_history.resize(walls.planes.size());
    effects.push_back(std::make_unique<WallContacts<PlaneSpec, Normal, Tangential>>(
        std::move(walls.planes), mats, skin, s.policy));
  }
  if (!walls.cylinders.empty()) {
    if constexpr (Tangential::kHasHistory) state.cylinder_history.resize(walls.cylinders.size());
    effects.push_back(std::make_unique<WallContacts<CylinderSpec, Normal, Tangential>>(
        std::move(walls.cylinders), mats, skin, s.policy));
  }
  add_membrane_contacts<Normal, Tangential>(effects, mats, membrane, skin, s.policy);
}

}  // namespace

void add_contact_effects(EffectList& effects, State& state, const MaterialTable& mats,
                         const ContactSettings& settings, SceneWalls walls, double skin,
                         const std::optional<MembraneSettings>& membrane) {
  // read_contact_settings accepted both names: each visitor finds its law.
  with_law<NormalLaws>(settings.normal, [&]<class N>(std::type_identity<N>) {
    with_law<TangentialLaws>(settings.tangential, [&]<class T>(std::type_identity<T>) {
      add_with_laws<N, T>(effects, state, mats, settings, std::move(walls), skin, membrane);
    });
  });
}

}  // namespace granbeam
